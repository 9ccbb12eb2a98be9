"""generated/ is reproducible from the theory, carries its birth certificate, and each kernel
equals its SymPy matrix."""
import json
import os
import re
import shutil
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from symblade import codegen, fingerprint
from symblade.fem import kernels
from symblade.cli import main
from symblade.errors import SymbladeWarning, TheoryError
from symblade.theory import equation, memo
from symblade.theory import kinematics as kin
from symblade.theory.element import (ELEMENT_PARAMETERS, element_theory, output_names,
                                     stiffness_parts, strain_fields)

ROOT = Path(__file__).resolve().parents[1]


def test_generated_is_up_to_date_by_its_hashes_alone(monkeypatch):
    """`generate --check` decides from the recorded hashes: nothing is derived (its time is a
    benchmark item, docs/performance.md (f))."""
    def no_derivation(*args, **kwargs):
        raise AssertionError("generate --check derived a module")

    monkeypatch.setattr(codegen, "derived", no_derivation)
    monkeypatch.setattr(codegen, "generated_sources", no_derivation)
    assert main(["generate", "--check"]) == 0


def check_full(directory: Path, environment: dict) -> subprocess.CompletedProcess:
    """`symblade generate --check --full`, in a process of its own, deriving every module
    itself (no derivation product read back: symblade.theory.memo off)."""
    env = {name: value for name, value in environment.items()
           if name != memo.ENVIRONMENT_VARIABLE}
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), environment.get("PYTHONPATH", "")])
    return subprocess.run([sys.executable, "-m", "symblade", "generate", "--check", "--full"],
                          cwd=ROOT, env=env, capture_output=True, text=True)


BACKGROUND = {"generate_check_full": check_full}  # it runs beside the other tests (conftest.py)


def test_generated_is_what_the_theory_produces(background):
    """Every module and theory document derived afresh (in other processes than the ones that
    wrote them) equals the committed file byte for byte: the derivation is deterministic."""
    done = background["generate_check_full"].result()
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]


def test_every_generated_file_carries_its_birth_certificate():
    """Each module records what it is derived from, the package the theory's hash (the files
    on disk: the test above shows they are what the theory produces)."""
    inputs = codegen.module_inputs()
    directory = kernels.generated_directory()
    for name in (*codegen.generators(), "__init__.py"):
        text = (directory / name).read_text()
        header, _ = fingerprint.split_module(text)
        assert fingerprint.body_matches(text), name
        if name == "__init__.py":
            assert fingerprint.recorded_hashes(header)["THEORY_SOURCE_HASH"] == \
                fingerprint.theory_source_hash()
        else:
            assert fingerprint.recorded_inputs(header) == inputs[name], name


def _copy_with(tmp_path, edits):
    """A copy of the package with text edits; the module inputs it computes."""
    shutil.copytree(ROOT / "symblade", tmp_path / "symblade")
    shutil.copy2(ROOT / "pyproject.toml", tmp_path)
    for relative, old, new in edits:
        path = tmp_path / "symblade" / relative
        text = path.read_text()
        assert text.count(old) == 1, (relative, old)
        path.write_text(text.replace(old, new))
    done = subprocess.run([sys.executable, "-c", "import json, warnings; "
                           "warnings.simplefilter('ignore'); from symblade import codegen; "
                           "print(json.dumps(codegen.module_inputs()))"],
                          cwd=tmp_path, env=dict(os.environ, PYTHONPATH=str(tmp_path)),
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    return json.loads(done.stdout)


def _touched(inputs):
    current = codegen.module_inputs()
    return {name for name, recorded in inputs.items() if recorded != current.get(name)}


def test_a_change_is_an_input_of_the_modules_it_reaches(tmp_path):
    """A term in the strain energy (declared once, theory/beam_energies.py) is an input of the
    kernels built from the strain energy, the linear element's and the geometrically exact
    statics' and the steady strains' Hessian, and of no others; a new section constant of the
    element kernels, the steady strains' Hessian, the classic
    mapping, the statics and the deformed modes' inertia (whose declared strain and kinetic
    energies may use any declared constant), not of the tip body (it reads the symbols it uses,
    not the list)."""
    energy = _copy_with(tmp_path / "energy", [(
        "theory/beam_energies.py",
        "return (strains.T * beam.stiffness * strains)[0, 0] / 2",
        "return (strains.T * beam.stiffness * strains)[0, 0] / 2 + beam.displacement[2]**2")])
    elements = {f"element_order{order}.py" for order in kernels.orders()}
    assert _touched(energy) == {"parameters.py", "station.py", "steady_strain.py", "statics.py",
                                *elements}
    constant = _copy_with(tmp_path / "constant", [(
        "theory/parameters.py", '    Constant("mass_inertia_flap",',
        '    Constant("k_f", ("k_f",), "N/m^2", "nonnegative", "a foundation", (0.0,)),\n'
        '    Constant("mass_inertia_flap",')])
    assert _touched(constant) == {"parameters.py", "station.py", "steady_strain.py",
                                  "cutting_forces.py", "classic.py", "statics.py",
                                  "deformed_inertia.py", *elements}
    unchanged = _copy_with(tmp_path / "comment", [(
        "theory/statics.py", "from . import kinematics as kin",
        "from . import kinematics as kin  # a comment")])
    assert _touched(unchanged) == set()


def test_check_says_which_files_are_stale_and_why(tmp_path):
    copy = tmp_path / "generated"
    shutil.copytree(kernels.generated_directory(), copy)
    assert codegen.stale_files(copy) == {}
    edited = copy / "element_order2.py"
    edited.write_text(edited.read_text().replace("out[0, 0, 0] = ", "out[0, 0, 0] = 2.0*", 1))
    text = (copy / "statics.py").read_text()
    (copy / "statics.py").write_text(re.sub(r"'theory/statics.py': '[0-9a-f]+'",
                                            "'theory/statics.py': '000000000000'", text))
    (copy / "root.py").unlink()
    stale = codegen.stale_files(copy)
    assert "edited" in stale[edited]
    assert stale[copy / "statics.py"] == "inputs changed: theory/statics.py"
    assert stale[copy / "root.py"] == "missing"
    assert set(stale) == {edited, copy / "statics.py", copy / "root.py", copy / "__init__.py"}


def test_a_declared_constant_written_as_a_plain_symbol_is_the_declared_one():
    """sp.Symbol("EA") has no assumptions, the declared EA is positive: in an energy it is
    taken as the declared constant; where it is not, the message says what differs."""
    plain = sp.Symbol("mass_per_length")
    assert plain != kin.mass_per_length
    density = equation._stiffness(lambda: plain * kin.w**2 / 2)()
    assert density.free_symbols == {kin.mass_per_length}
    with pytest.raises(TheoryError, match="mass_per_length is declared as positive, used "
                                          "without assumptions"):
        codegen.check_symbols([plain * kin.w**2], ELEMENT_PARAMETERS + kin.FIELDS, "strain energy")


def test_comments_and_docstrings_are_no_theory_change(tmp_path):
    sources = []
    for path in fingerprint.THEORY_SOURCES:
        copy = tmp_path / path.parent.name / path.name
        copy.parent.mkdir(exist_ok=True)
        copy.write_text(path.read_text().replace('"""', '"""Reworded. ', 1) + "\n# a comment\n")
        sources.append(copy)
    assert fingerprint.theory_source_hash(sources) == fingerprint.theory_source_hash()
    energies = tmp_path / "theory" / "beam_energies.py"
    term = "kin.twist_rate * twist + twist**2 / 2"  # the helical fibre's stretch (B2)
    assert term in energies.read_text()
    energies.write_text(energies.read_text().replace(term, "kin.twist_rate * twist + twist**2 / 3"))
    assert fingerprint.theory_source_hash(sources) != fingerprint.theory_source_hash()
    with pytest.warns(SymbladeWarning, match="symblade generate"):
        assert not kernels.check_theory(sources)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert kernels.check_theory()


def test_an_edited_generated_module_is_refused(tmp_path):
    copy = tmp_path / "generated"
    shutil.copytree(kernels.generated_directory(), copy)
    path = copy / "element_order3.py"
    text = path.read_text()
    position = text.index("out[0, 0, 0] = ")
    path.write_text(text[:position] + "out[0, 0, 0] = 2.0*" + text[position + 15:])
    with pytest.raises(TheoryError, match="edited by hand"):
        kernels._verified_source(path)
    kernels._verified_source(copy / "element_order2.py")  # the untouched ones load


def test_an_undeclared_symbol_is_refused():
    foundation = sp.Symbol("k_foundation")
    with pytest.raises(TheoryError, match="k_foundation"):
        codegen.check_symbols([kin.mass_per_length * kin.du**2 + foundation * kin.w**2],
                              ELEMENT_PARAMETERS + kin.FIELDS, "strain energy")


def test_the_strain_fields_are_those_no_rigid_motion_loads():
    assert strain_fields() == (kin.du, kin.ddv, kin.ddw, kin.dphi, kin.gamma_y, kin.dgamma_y,
                               kin.gamma_z, kin.dgamma_z)
    assert stiffness_parts() == {"Ks": "deformation", "Kf": "nodal", "Kg": "split"}


def _random_parameters(rng):
    """Every kernel argument, from the declarations, at a random physical value."""
    values = dict(length=0.3, radius_start=2.1, outboard_N_x=2e3, outboard_Q_y=50.0,
                  outboard_Q_z=-7.0, outboard_M_x=-3.0, outboard_M_y=9.0, outboard_M_z=-11.0)
    typical = dict(mass_per_length=30.0, EA=7e8, EI_flap=2e5, EI_lag=3e6, GJ=1.8e5,
                   mass_inertia_flap=0.006, mass_inertia_lag=0.09)
    declarations = kernels.declarations()
    for constant in (*declarations.KERNEL_CONSTANTS, *declarations.BLADE_CONSTANTS):
        for component in constant["components"]:
            values[component] = typical.get(component, 0.2 if constant["rule"] == "real" else 1.0)
    for name in declarations.ELEMENT_PARAMETERS:  # the steady strains, inputs beside the loads
        if name.startswith("steady_strain_"):
            values[name] = 3e-6
    values["precone"] = 0.05
    return {k: v * (1 + 0.2 * rng.uniform(-1, 1)) for k, v in values.items()}


@pytest.mark.parametrize("order", [1, 3])
def test_kernel_equals_the_sympy_matrices(order):
    rng = np.random.default_rng(order)
    values = _random_parameters(rng)
    symbols = {str(s): s for s in ELEMENT_PARAMETERS}
    theory = element_theory(order)
    substitution = {symbols[k]: sp.Float(v, 30) for k, v in values.items()}
    row = kernels.table(kernels.declarations().ELEMENT_PARAMETERS, values, 1)
    kernel = kernels.element_matrices(order, row)[0]
    # the matrices in their coefficient symbols at the coefficients' values (30 digits): the
    # explicit matrices' values (theory.explicit_matrices), without expanding them symbolically
    numeric = {c: e.xreplace(substitution).evalf(30) for c, e in theory.coefficients.items()}
    numeric.update(substitution)
    for k, name in enumerate(output_names()):
        exact = np.array(theory.matrices[name].xreplace(numeric).evalf(30), dtype=float)
        scale = np.abs(exact).max()
        assert np.abs(kernel[k] - exact).max() <= 1e-12 * scale, name


@pytest.mark.parametrize("order", [1, 2, 3])
def test_the_deformation_stiffness_loads_no_rigid_motion(order):
    """Ks, solved in deformation coordinates, is zero on the element's rigid transports."""
    values = _random_parameters(np.random.default_rng(7))
    row = kernels.table(kernels.declarations().ELEMENT_PARAMETERS, values, 1)
    stiffness = kernels.element_matrices(order, row)[0, output_names().index("Ks")]
    names = kernels.element_module(order).DOF_NAMES
    length = values["length"]
    for field in ("u", "v", "dv", "w", "dw", "phi"):
        motion = np.zeros(len(names))
        motion[names.index(f"{field}_a")] = motion[names.index(f"{field}_b")] = 1.0
        if field in ("dv", "dw"):
            motion[names.index(f"{field[1]}_b")] = length
        assert np.abs(stiffness @ motion).max() <= 1e-9 * np.abs(stiffness).max(), field
