"""Derivation products kept between processes (symblade.theory.memo): derived once per content,
read back as the same expression, derived again when what they come from changes."""
import sympy as sp

from symblade.theory import memo

x, y = sp.symbols("x y", positive=True)


def test_a_product_is_derived_once_per_content_and_read_back_the_same(tmp_path, monkeypatch):
    monkeypatch.setenv(memo.ENVIRONMENT_VARIABLE, str(tmp_path))
    calls = []

    def derive(expression):
        def run():
            calls.append(expression)
            return [sp.diff(expression, x, y), {(0, 1): sp.sqrt(expression)}]
        return run

    first = memo.remembered("test", (x**3 * y**2,), derive(x**3 * y**2))
    again = memo.remembered("test", (x**3 * y**2,), derive(x**3 * y**2))
    assert calls == [x**3 * y**2]
    assert sp.srepr(again) == sp.srepr(first) and again[1][(0, 1)].is_positive
    other = memo.remembered("test", (x**3 * y,), derive(x**3 * y))
    assert calls == [x**3 * y**2, x**3 * y] and other[0] == 3 * x**2
    assert memo.remembered("other kind", (x**3 * y**2,), derive(x**3 * y**2)) == first
    assert len(calls) == 3  # the kind is part of the key
    assert not list(tmp_path.glob("*.part"))


def test_without_the_directory_nothing_is_kept(tmp_path, monkeypatch):
    monkeypatch.delenv(memo.ENVIRONMENT_VARIABLE, raising=False)
    calls = []
    for _ in range(2):
        memo.remembered("test", (x,), lambda: calls.append(1) or x)
    assert calls == [1, 1]


def test_an_unreadable_product_is_derived_again(tmp_path, monkeypatch):
    monkeypatch.setenv(memo.ENVIRONMENT_VARIABLE, str(tmp_path))
    memo.remembered("test", (y,), lambda: y**2)
    (stored,) = tmp_path.glob("test-*.pickle")
    stored.write_bytes(b"garbled")
    assert memo.remembered("test", (y,), lambda: y**3) == y**3


def test_an_edit_of_the_deriving_module_is_a_new_key(tmp_path, monkeypatch):
    monkeypatch.setenv(memo.ENVIRONMENT_VARIABLE, str(tmp_path / "products"))
    module = tmp_path / "deriving.py"
    calls = []
    for body in ("x**2", "x**2", "x**3"):
        module.write_text(f"def derive():\n    calls.append({body!r})\n    return {body}\n")
        namespace = {"x": x, "calls": calls}
        exec(compile(module.read_text(), str(module), "exec"), namespace)
        assert memo.remembered("test", (x,), namespace["derive"]) == sp.sympify(body,
                                                                                 locals={"x": x})
    assert calls == ["x**2", "x**3"]
