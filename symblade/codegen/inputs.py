"""What a generated module is derived from: the parts of the theory its generator reaches.

Starting from the generator function (in symblade.codegen), every name it uses is followed:
a function or class of symblade.codegen or symblade.theory counts by its syntax tree (without
docstrings) and the names it uses in turn; a module-level value (a symbol, a matrix, a tuple of
declarations) counts by its value as evaluated, printed exactly (``srepr``), together with the
code of any theory class it is an instance of; a value that cannot be printed exactly (a
function, a lambda in a declaration) counts by the code that makes it.  A name the theory does
not define (SymPy, the standard library) is no input: the SymPy version is recorded instead.

So adding a section constant to ``parameters.SECTION`` is an input of the modules whose
generators read ``SECTION`` (the element kernels, the classic mapping) but not of the statics,
which read the symbols of the constants they use; a new term in the strain energy is an input
of the kernels that contain the strain energy and of no others.  A module whose inputs did not
change is not derived again.
"""
from __future__ import annotations

import ast
import dataclasses
import hashlib
import importlib
import importlib.util
from pathlib import Path

import sympy as sp

from ..fingerprint import without_docstrings

PACKAGE = __name__.rsplit(".", 2)[0]  # "symblade"
SCOPES = (f"{PACKAGE}.theory", f"{PACKAGE}.codegen")


class _Unprintable(Exception):
    """A value with no exact, address-free printed form."""


def _printed(value) -> str:
    if isinstance(value, (sp.Basic, sp.MatrixBase)):
        return sp.srepr(value)
    if value is None or isinstance(value, (bool, int, float, complex, str, bytes)):
        return repr(value)
    if isinstance(value, (tuple, list, frozenset, set)):
        items = [_printed(v) for v in value]
        if isinstance(value, (set, frozenset)):
            items.sort()
        return f"{type(value).__name__}({', '.join(items)})"
    if isinstance(value, dict):
        return "dict(" + ", ".join(f"{_printed(k)}: {_printed(v)}" for k, v in value.items()) + ")"
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        fields = ", ".join(f"{f.name}={_printed(getattr(value, f.name))}"
                           for f in dataclasses.fields(value))
        return f"{type(value).__qualname__}({fields})"
    raise _Unprintable(type(value).__name__)


def _theory_classes(value) -> set:
    """(module, class name) of the theory classes a value is made of."""
    found = set()
    if isinstance(value, (tuple, list, frozenset, set)):
        for v in value:
            found |= _theory_classes(v)
    elif isinstance(value, dict):
        for k, v in value.items():
            found |= _theory_classes(k) | _theory_classes(v)
    elif type(value).__module__.startswith(SCOPES):
        found.add((type(value).__module__, type(value).__name__))
        if dataclasses.is_dataclass(value):
            for f in dataclasses.fields(value):
                found |= _theory_classes(getattr(value, f.name))
    return found


_SCOPES = (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda, ast.ClassDef, ast.ListComp,
           ast.SetComp, ast.DictComp, ast.GeneratorExp)


def _local_names(scope: ast.AST) -> set:
    """The names a function (lambda, comprehension, class body) binds in its own scope."""
    names = set()
    if isinstance(scope, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
        arguments = scope.args
        names |= {a.arg for a in (*arguments.posonlyargs, *arguments.args,
                                  *arguments.kwonlyargs)}
        names |= {a.arg for a in (arguments.vararg, arguments.kwarg) if a is not None}
    pending = list(ast.iter_child_nodes(scope))
    while pending:
        node = pending.pop()
        if isinstance(node, ast.Name) and isinstance(node.ctx, (ast.Store, ast.Del)):
            names.add(node.id)
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            names.add(node.name)
            pending.extend(node.decorator_list)  # evaluated in this scope; the body is not
            continue
        elif isinstance(node, (ast.Import, ast.ImportFrom)):
            names |= {(a.asname or a.name).split(".")[0] for a in node.names}
        if isinstance(node, _SCOPES):
            if isinstance(node, (ast.ListComp, ast.SetComp, ast.DictComp, ast.GeneratorExp)):
                pending.append(node.generators[0].iter)  # the first iterable: this scope's
            continue
        pending.extend(ast.iter_child_nodes(node))
    return names


def _free_names(node: ast.AST, shadowed: frozenset = frozenset()):
    """The Name nodes of ``node`` that refer to module-level (global) names: not bound in an
    enclosing function, lambda or comprehension scope of ``node``."""
    if isinstance(node, _SCOPES) and not isinstance(node, ast.ClassDef):
        shadowed = shadowed | _local_names(node)
    if isinstance(node, ast.Name):
        if node.id not in shadowed:
            yield node
        return
    for child in ast.iter_child_nodes(node):
        yield from _free_names(child, shadowed)


def _is_module(name: str) -> bool:
    if not name.startswith(SCOPES):
        return False
    try:
        return importlib.util.find_spec(name) is not None
    except ModuleNotFoundError:  # an attribute of a module, not a submodule
        return False


class _Source:
    """One module of the theory or the generator: its top-level definitions and imports."""

    def __init__(self, name: str, text: str):
        self.name = name
        self.module = importlib.import_module(name)
        path = Path(self.module.__file__)
        self.label = f"{path.parent.name}/{path.name}"
        tree = without_docstrings(ast.parse(text, filename=str(path)))
        self.definitions, self.modules, self.names, self.printed = {}, {}, {}, {}
        for node in tree.body:
            if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
                self.definitions[node.name] = node
            elif isinstance(node, (ast.Assign, ast.AnnAssign)):
                for target in node.targets if isinstance(node, ast.Assign) else [node.target]:
                    for part in ast.walk(target):
                        if isinstance(part, ast.Name):
                            self.definitions.setdefault(part.id, node)
            elif isinstance(node, ast.ImportFrom):
                self._bind(node)

    def resolve(self, node: ast.ImportFrom) -> str | None:
        """The absolute name of the module an import reads from."""
        if node.level == 0:
            return node.module
        base = self.name.split(".")
        base = base[:len(base) - node.level + (1 if self.module.__file__.endswith("__init__.py")
                                              else 0)]
        return ".".join(base + ([node.module] if node.module else []))

    def _bind(self, node: ast.ImportFrom) -> None:
        origin = self.resolve(node)
        for alias in node.names:
            bound = alias.asname or alias.name
            candidate = f"{origin}.{alias.name}"
            if _is_module(candidate):
                self.modules[bound] = candidate
            elif origin.startswith(SCOPES):
                self.names[bound] = (origin, alias.name)


def _definition(module: _Source, name: str, node: ast.AST) -> tuple:
    """(printed form, whether it is the value) of a top-level definition: a value by its exact
    print where it has one, else (functions, classes, lambdas) by its code."""
    if isinstance(node, (ast.Assign, ast.AnnAssign)):
        try:
            return _printed(getattr(module.module, name)), True
        except _Unprintable:
            pass
    return ast.dump(node, annotate_fields=False), False


_PARSED = {}  # module name -> (its text, _Source): parsed once per text


def _source(name: str) -> _Source:
    text = Path(importlib.import_module(name).__file__).read_text()
    if name not in _PARSED or _PARSED[name][0] != text:
        _PARSED[name] = (text, _Source(name, text))
    return _PARSED[name][1]


def generator_inputs(function: str) -> dict:
    """{source file: hash of the parts of it that ``function`` (a generator of symblade.codegen)
    reaches}, sorted by file."""
    sources, parts, pending, seen = {}, {}, [(f"{PACKAGE}.codegen", function)], set()

    def source(name):
        if name not in sources:
            sources[name] = _source(name)
        return sources[name]

    def everything(name):
        whole = source(name)
        pending.extend((whole.name, n) for n in whole.definitions)

    def follow(module, node):
        modules, names = dict(module.modules), dict(module.names)
        for inner in ast.walk(node):  # imports inside the definition
            if isinstance(inner, ast.ImportFrom):
                origin = module.resolve(inner)
                for alias in inner.names:
                    candidate = f"{origin}.{alias.name}"
                    if _is_module(candidate):
                        modules[alias.asname or alias.name] = candidate
                    elif origin.startswith(SCOPES):
                        names[alias.asname or alias.name] = (origin, alias.name)
        free = {id(name) for name in _free_names(node)}
        bases = set()
        for inner in ast.walk(node):
            if isinstance(inner, ast.Attribute) and isinstance(inner.value, ast.Name) and \
                    inner.value.id in modules:
                bases.add(id(inner.value))
                pending.append((modules[inner.value.id], inner.attr))
        for inner in ast.walk(node):
            if not isinstance(inner, ast.Name) or id(inner) in bases or id(inner) not in free:
                continue
            if inner.id in modules:  # a theory module used as an object: all of it
                everything(modules[inner.id])
            elif inner.id in names:
                pending.append(names[inner.id])
            elif inner.id in module.definitions:
                pending.append((module.name, inner.id))

    while pending:
        key = pending.pop()
        if key in seen:
            continue
        seen.add(key)
        module = source(key[0])
        node = module.definitions.get(key[1])
        if node is None:
            if key[1] in module.modules:  # ``from . import x`` re-exported: the module x
                everything(module.modules[key[1]])
            elif key[1] in module.names:
                pending.append(module.names[key[1]])
            continue
        if key[1] not in module.printed:
            module.printed[key[1]] = _definition(module, key[1], node)
        text, by_value = module.printed[key[1]]
        if by_value:
            pending.extend(_theory_classes(getattr(module.module, key[1])))
        else:
            follow(module, node)
        parts.setdefault(module.label, []).append(f"{key[1]}={text}")
    return {label: hashlib.sha256("\n".join(sorted(texts)).encode()).hexdigest()[:12]
            for label, texts in sorted(parts.items())}
