"""Birth certificates of the generated kernels: hashes of the theory's code and of each generated
module's body (no SymPy, so that ``import symblade`` can check them cheaply)."""
from __future__ import annotations

import ast
import hashlib
import re
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent
# The code that determines the generated kernels: the theory and its generator.
THEORY_SOURCES = tuple(sorted((PACKAGE / "theory").glob("*.py"))) + \
    tuple(sorted((PACKAGE / "codegen").glob("*.py")))
BODY_MARKER = "# ---- generated body ----"


def generated_directory() -> Path:
    """Where this copy of symblade keeps its generated kernels: inside the package when installed
    (a wheel), beside it in a source tree (the one holding pyproject.toml)."""
    installed = PACKAGE / "generated"
    if (installed / "__init__.py").exists() or not (PACKAGE.parent / "pyproject.toml").exists():
        return installed
    return PACKAGE.parent / "generated"


def without_docstrings(tree: ast.AST) -> ast.AST:
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if isinstance(body, list) and body and isinstance(body[0], ast.Expr) and \
                isinstance(body[0].value, ast.Constant) and isinstance(body[0].value.value, str):
            node.body = body[1:] or [ast.Pass()]
    return tree


def recorded_inputs(header: str) -> dict | None:
    """The INPUTS a generated module's header records (symblade.codegen.inputs), None if none."""
    found = re.search(r"^INPUTS = (\{.*?\})$", header, re.M | re.S)
    return ast.literal_eval(found.group(1)) if found else None


def theory_source_hash(sources=None) -> str | None:
    """Hash of the theory's code and its generator's: their syntax trees without docstrings, so
    that comments, docstrings and layout are no change.  None where a source is not readable
    (an installation without them)."""
    digest = hashlib.sha256()
    for path in sources or THEORY_SOURCES:
        try:
            tree = without_docstrings(ast.parse(Path(path).read_text(), filename=str(path)))
        except (OSError, SyntaxError):
            return None
        digest.update(Path(path).name.encode())
        digest.update(ast.dump(tree, annotate_fields=False).encode())
    return digest.hexdigest()[:16]


def body_hash(body: str) -> str:
    return hashlib.sha256(body.encode()).hexdigest()[:16]


def split_module(text: str):
    """(header, body) of a generated module's text, or None if it has no body marker."""
    header, marker, body = text.partition(BODY_MARKER + "\n")
    return (header, body) if marker else None


def recorded_hashes(header: str) -> dict:
    """The THEORY_SOURCE_HASH and BODY_HASH a generated module's header records."""
    return dict(re.findall(r'^(THEORY_SOURCE_HASH|BODY_HASH) = "([0-9a-f]+)"$', header, re.M))


def body_matches(text: str) -> bool:
    """The module's body is the one its header's BODY_HASH was computed from."""
    parts = split_module(text)
    return parts is not None and recorded_hashes(parts[0]).get("BODY_HASH") == body_hash(parts[1])
