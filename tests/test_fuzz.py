"""Fuzzing the inputs: random field values of Section, TipMass and Blade, and mutated tokens of
the shipped BModes and HAWC2 files.  Every outcome is a result with finite frequencies or a
SymbladeError, never another exception."""
import math
import re
import shutil
import tempfile
import warnings
from dataclasses import fields, replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import symblade
from symblade import SymbladeError
from symblade.io.bmodes import read_bmodes
from symblade.io.beamdyn import read_beamdyn
from symblade.io.hawc2 import read_hawc2_st
from symblade.io.windio import read_windio

# no deadline: the examples run on shared CI machines, where a first call also compiles kernels;
# speed is measured by the benchmarks, not here
FUZZ = settings(max_examples=40, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow])
READER_FUZZ = settings(max_examples=25, deadline=None, derandomize=True,
                       suppress_health_check=[HealthCheck.too_slow])

NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, -1.0, 1e-300, 1e300, -1e300, 5e-324, 1.7e308, math.inf, -math.inf,
                     math.nan, 1e-12, 1e12, 10**400, -10**400]),  # integers past doubles
    st.integers(min_value=-10**30, max_value=10**30))
ANYTHING = st.one_of(NUMBERS, st.booleans(), st.none(), st.text(max_size=5),
                     st.tuples(NUMBERS, NUMBERS), st.lists(NUMBERS, max_size=7))


def _run(make_blade, speed=6.0):
    """Build and solve; return the result, or None for a SymbladeError."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            blade = make_blade()
            result = symblade.solve(blade, speed, n_elements=6, n_modes=3)
        except SymbladeError:
            return None
    assert np.all(np.isfinite(result.frequencies_hz)), result.frequencies_hz
    return result


@pytest.fixture(scope="module", autouse=True)
def compiled():
    _run(lambda: symblade.princeton_blade("IV"))


SECTION_NAMES = [f.name for f in fields(symblade.Section)]


@FUZZ
@given(changes=st.dictionaries(st.sampled_from(SECTION_NAMES), ANYTHING, min_size=1, max_size=3),
       speed=st.one_of(st.just(6.0), NUMBERS))
def test_section_fields(changes, speed):
    base = symblade.princeton_blade("IV")
    result = _run(lambda: replace(base, section=replace(base.section, **changes)),
                  speed if isinstance(speed, float) else 6.0)
    assert result is None or result.n_elements == 6


SCALAR_SECTION_NAMES = [name for name in SECTION_NAMES
                        if isinstance(getattr(symblade.princeton_blade("IV").section, name), float)]


@FUZZ
@given(scales=st.dictionaries(st.sampled_from(SCALAR_SECTION_NAMES),
                              st.integers(-300, 300).map(lambda e: 10.0**e), min_size=1,
                              max_size=4),
       length_scale=st.integers(-300, 300).map(lambda e: 10.0**e),
       speed=st.integers(-200, 200).map(lambda e: 10.0**e))
def test_scaled_section_fields(scales, length_scale, speed):
    """Valid but extreme values: each chosen constant times a power of ten."""
    base = symblade.princeton_blade("IV")

    def make():
        section = replace(base.section, **{name: getattr(base.section, name) * scale
                                           for name, scale in scales.items()})
        return replace(base, section=section, length=base.length * length_scale)

    _run(make, speed)


@FUZZ
@given(length=st.one_of(st.just(8.0), ANYTHING), hub=st.one_of(st.just(0.0), ANYTHING),
       precone=st.one_of(st.just(0.0), ANYTHING),
       tip=st.one_of(st.none(), st.builds(lambda m, c, i: (m, c, i), ANYTHING,
                                          st.one_of(st.just((0.0, 0.0, 0.0)), ANYTHING),
                                          st.one_of(st.just((0.0,) * 6), ANYTHING))),
       speed=NUMBERS)
def test_blade_fields(length, hub, precone, tip, speed):
    section = symblade.princeton_blade("IV").section

    def make():
        tip_mass = None if tip is None else symblade.TipMass(*tip)
        return symblade.Blade(length=length, section=section, hub_radius=hub,
                              precone_deg=precone, tip_mass=tip_mass)

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            result = symblade.solve(make(), speed, n_elements=4, n_modes=3)
        except SymbladeError:
            return
    assert np.all(np.isfinite(result.frequencies_hz))


HINGE_FUZZ = settings(max_examples=20, deadline=None, derandomize=True,
                      suppress_health_check=[HealthCheck.too_slow])
OFFSETS = st.tuples(st.floats(-0.5, 0.5), st.floats(-0.5, 0.5))
SPRINGS = st.one_of(st.just(0.0), st.floats(0.0, 1e7), st.just(math.inf))  # N m/rad


@HINGE_FUZZ
@given(hinges=st.sampled_from([(True, False), (False, True), (True, True)]),
       flap_spring=SPRINGS, lag_spring=SPRINGS, hub=st.floats(0.0, 2.0),
       precone=st.floats(-10.0, 10.0), center_of_gravity=OFFSETS, neutral_axis=OFFSETS,
       pitch=st.floats(-30.0, 30.0), speed=st.floats(0.0, 10.0))
def test_hinged_roots(hinges, flap_spring, lag_spring, hub, precone, center_of_gravity,
                      neutral_axis, pitch, speed):
    """Hinged roots with random springs, offsets, precone and speeds (the bad values of each
    field are the other tests' and tests/test_input_validation.py's): a result with finite
    frequencies and a free hinge that carries no moment, or a SymbladeError."""
    flap, lag = hinges
    base = symblade.princeton_blade("I")

    def make():
        section = replace(base.section, center_of_gravity=center_of_gravity,
                          neutral_axis=neutral_axis, pitch_deg=pitch)
        return symblade.Blade(base.length, section, hub_radius=hub, precone_deg=precone,
                              root=symblade.Root.hinge(flap, lag, flap_spring, lag_spring))

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            blade = make()
            result = symblade.solve(blade, speed, n_elements=4, n_modes=2)
            forces = symblade.cutting_forces(blade, speed, [0.0])
        except SymbladeError:
            return
    assert np.all(np.isfinite(result.frequencies_hz))
    scale = abs(forces.normal_force[0]) * blade.length
    for free, spring, moment in ((flap, flap_spring, forces.flap_moment[0]),
                                 (lag, lag_spring, forces.lag_moment[0])):
        if free and spring == 0.0:
            assert abs(moment) <= 1e-8 * scale + 1e-12, (moment, scale)


TOKENS = st.one_of(st.sampled_from(["nan", "inf", "-inf", "-1", "0", "0.0", "1e309", "1e-309",
                                    "1e300", "-1e300", "abc", "1.5", "2", "1D3", "'", "''",
                                    "'a b'", "#1", "$1", "$1 2", "0x10", "\u00e9", "999999999"]),
                   st.text(alphabet="0123456789.eE+-", min_size=1, max_size=6),
                   st.floats(allow_nan=True).map(repr))


def _mutated(text, data):
    """The text with a few of its whitespace-separated tokens replaced (or deleted)."""
    spans = [m.span() for m in re.finditer(r"\S+", text)]
    picks = data.draw(st.lists(st.integers(0, len(spans) - 1), min_size=1, max_size=3,
                               unique=True))
    pieces, last = [], 0
    for index in sorted(picks):
        start, end = spans[index]
        token = data.draw(st.one_of(TOKENS, st.just("")))
        pieces += [text[last:start], token]
        last = end
    return "".join(pieces + [text[last:]])


def _check_reader(read):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            blade, speed = read()
        except SymbladeError:
            return
    _run(lambda: blade, speed)


@READER_FUZZ
@given(data=st.data(), which=st.sampled_from(["main", "sections"]))
def test_bmodes_tokens(data, which):
    bmi = Path(symblade.data_path("blades/Test01_nonunif_blade.bmi"))
    sections = Path(symblade.data_path("blades/blade_sec_props.dat"))
    with tempfile.TemporaryDirectory() as directory:
        directory = Path(directory)
        shutil.copy(bmi, directory / bmi.name)
        shutil.copy(sections, directory / sections.name)
        target = directory / (bmi.name if which == "main" else sections.name)
        target.write_text(_mutated(target.read_text(), data))

        def read():
            case = read_bmodes(directory / bmi.name)
            return case.blade, case.rotor_speed_hz

        _check_reader(read)


@READER_FUZZ
@given(data=st.data(), name=st.sampled_from(["IEA_15MW_RWT_Blade_st_FPM.st",
                                             "IEA-15-240-RWT_BeamDyn_blade.dat",
                                             "IEA-15-240-RWT.yaml"]))
def test_matrix_file_tokens(data, name):
    source = Path(symblade.data_path(name))
    with tempfile.TemporaryDirectory() as directory:
        path = Path(directory) / source.name
        path.write_text(_mutated(source.read_text(), data))
        if name.endswith(".st"):
            _check_reader(lambda: (read_hawc2_st(path), 0.1))
        elif name.endswith(".dat"):
            _check_reader(lambda: (read_beamdyn(path, length=117.0), 0.1))
        else:
            _check_reader(lambda: (read_windio(path).blade, 0.1))


@READER_FUZZ
@given(data=st.data())
def test_hawc2_tokens(data):
    st_file = Path(symblade.data_path("blades/DTU_10MW_RWT_Blade_st.dat"))
    with tempfile.TemporaryDirectory() as directory:
        path = Path(directory) / st_file.name
        path.write_text(_mutated(st_file.read_text(), data))
        _check_reader(lambda: (read_hawc2_st(path), 0.1))


# --- the command line ------------------------------------------------------------------------

CLI_FUZZ = settings(max_examples=30, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow])
BAD_VALUES = ["0", "-1", "nan", "inf", "-inf", "1e309", "-1e300", "1e-320", "abc", "", "2.5",
              "1" + "0" * 40, "0x10", "1e100"]
COUNTS = ["1", "2", "3", *BAD_VALUES]
# Per command: option -> the values drawn (besides the small mesh every run starts from)
CLI_OPTIONS = {
    "modes": {"--rotor-speed": ["0", "6", "20", *BAD_VALUES], "--elements": COUNTS,
              "--modes": [*COUNTS, "100000"], "--order": ["1", "3", "7", *BAD_VALUES],
              "--equilibrium": ["undeformed", "deformed", "bent"], "--length": BAD_VALUES,
              "--hub-radius": BAD_VALUES},
    "fan": {"--start": ["0", "5", *BAD_VALUES], "--to": ["1", "20", *BAD_VALUES],
            "--steps": ["2", "3", "1000000000000", *BAD_VALUES], "--modes": COUNTS,
            "--elements": COUNTS, "--mac-threshold": ["0.5", *BAD_VALUES],
            "--threads": ["1", "2", "0", "-3", "x"], "--orders": ["3", "0", "-1", "x"],
            "--rated": BAD_VALUES, "--equilibrium": ["undeformed", "deformed", "bent"]},
    "elastodyn": {"--rpm": ["0", "7.5", *BAD_VALUES], "--elements": ["4", "6", *BAD_VALUES],
                  "--modes": ["6", *COUNTS], "--length": ["117", *BAD_VALUES],
                  "--hub-radius": BAD_VALUES},
}
CLI_BASE = {"modes": ["--elements", "2", "--modes", "2"],
            "fan": ["--elements", "2", "--modes", "2", "--steps", "3", "--threads", "1"],
            "elastodyn": ["--elements", "4", "--modes", "6", "--length", "117"]}
# A mesh of this many elements is refused at once by the undeformed solve's resource guard;
# the deformed statics would first try to build it, so it is not drawn with them.
HUGE = "1" + "0" * 40


@pytest.fixture(scope="module")
def cli_files(tmp_path_factory):
    """Blade files for the command line: good ones, and ones no reader can take."""
    directory = tmp_path_factory.mktemp("cli")
    (directory / "empty.toml").write_text("")
    (directory / "binary.bmi").write_bytes(bytes(range(256)) * 8)
    (directory / "folder.st").mkdir()
    (directory / "occupied").write_text("a file where a directory is asked")
    return {"toml": str(symblade.data_path("princeton_IV.toml")),
            "bmodes": str(symblade.data_path("blades/Test01_nonunif_blade.bmi")),
            "elastodyn": str(symblade.data_path("blades/IEA-15-240-RWT_ElastoDyn_blade.dat")),
            "missing": str(directory / "missing.toml"), "empty": str(directory / "empty.toml"),
            "binary": str(directory / "binary.bmi"), "folder": str(directory / "folder.st"),
            "occupied": str(directory / "occupied"), "directory": str(directory)}


def _cli(argv):
    """(exit code, stderr) of ``symblade.cli.main(argv)`` in this process; argparse's exit is a
    code like any other."""
    import contextlib
    import io

    from symblade.cli import main

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err), \
            warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            code = main(argv)
        except SystemExit as exit_:
            code = exit_.code
    return code, err.getvalue()


@CLI_FUZZ
@given(data=st.data(), command=st.sampled_from(sorted(CLI_OPTIONS)),
       blade=st.sampled_from(["good", "good", "missing", "empty", "binary", "folder", "bmodes"]))
def test_command_line_arguments(cli_files, data, command, blade):
    """Every run ends with exit code 0, or 2 and its error as the last line on stderr
    ("symblade <command>: ..."; argparse's usage and error for what it parses), never with a
    traceback."""
    good = cli_files["elastodyn" if command == "elastodyn" else "toml"]
    options = data.draw(st.lists(st.sampled_from(sorted(CLI_OPTIONS[command])), max_size=3,
                                 unique=True), label="options")
    argv = [command, good if blade == "good" else cli_files[blade], *CLI_BASE[command]]
    for option in options:  # --option=value: a value may start with "-"
        value = data.draw(st.sampled_from(CLI_OPTIONS[command][option]), label=option)
        if value == HUGE and "--equilibrium=deformed" in argv:
            value = "3"
        argv.append(f"{option}={value}")
    if data.draw(st.booleans(), label="--force"):
        argv.append("--force")
    output = data.draw(st.sampled_from([None, "folder", "occupied", "missing-dir"]),
                       label="output")
    if output is not None:
        target = {"folder": cli_files["folder"], "occupied": cli_files["occupied"],
                  "missing-dir": cli_files["directory"] + "/absent/out.csv"}[output]
        argv += ["--tables" if command == "elastodyn" else "--csv", target]
    code, err = _cli(argv)
    assert "Traceback" not in err, (argv, err)
    assert code in (0, 2), (argv, code, err)
    if code == 2:
        lines = err.splitlines()
        assert lines and lines[-1].startswith(f"symblade {command}: "), (argv, err)
# --- the statics and the modes about the deformed state (tiny meshes, few examples) ------------

STATICS_FUZZ = settings(max_examples=15, deadline=None, derandomize=True,
                        suppress_health_check=[HealthCheck.too_slow])
LOADS = st.one_of(st.just(0.0), st.floats(-1e5, 1e5), st.sampled_from([-1e4, 1e4, 5e-324]))
VECTORS = st.one_of(st.tuples(LOADS, LOADS, LOADS), ANYTHING)
CASES = st.sampled_from(["I", "II", "III", "IV"])


def _statics_outcome(call):
    """The equilibrium or None for a SymbladeError; only SymbladeWarnings on the way, and an
    equilibrium that is finite, its stability stated (warned of when unstable)."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            state = call()
        except SymbladeError:
            return None
    assert all(issubclass(w.category, symblade.SymbladeWarning) for w in caught), \
        [str(w.message) for w in caught]
    assert np.all(np.isfinite(state.node_positions)) and np.all(np.isfinite(state.cutting_forces))
    assert math.isfinite(state.smallest_tangent_eigenvalue)
    if np.any(state.loads.tip_moment):  # not conservative: the energy does not decide
        assert state.stable is None
    else:
        assert state.stable is (state.negative_tangent_eigenvalues == 0)
        assert state.stable or any("unstable equilibrium" in str(w.message) for w in caught)
    return state


@STATICS_FUZZ
@given(case=CASES, speed=st.one_of(st.floats(-8.0, 8.0), NUMBERS), tip_force=VECTORS,
       tip_moment=VECTORS, gravity=st.one_of(st.none(), VECTORS),
       n_elements=st.one_of(st.integers(1, 4), ANYTHING))
def test_static_equilibrium_inputs(case, speed, tip_force, tip_moment, gravity, n_elements):
    blade = symblade.princeton_blade(case)
    _statics_outcome(lambda: symblade.static_equilibrium(
        blade, speed, n_elements, tip_force=tip_force, tip_moment=tip_moment, gravity=gravity))


@STATICS_FUZZ
@given(case=CASES, speed=st.one_of(st.floats(-8.0, 8.0), NUMBERS),
       n_modes=st.one_of(st.integers(1, 30), ANYTHING),
       method=st.sampled_from(["auto", "sparse", "dense", "general", "other"]),
       tip=st.one_of(st.none(), st.floats(0.0, 1e6)))
def test_deformed_solve_inputs(case, speed, n_modes, method, tip):
    """Every outcome is a result with finite frequencies (growth judged: an unstable steady
    state has a growing mode among its lowest) or a SymbladeError."""
    blade = symblade.princeton_blade(case)
    if tip is not None:
        blade = replace(blade, tip_mass=symblade.TipMass(tip))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            result = symblade.solve(blade, speed, 3, n_modes, method=method,
                                    equilibrium="deformed")
        except SymbladeError:
            return
    assert all(issubclass(w.category, symblade.SymbladeWarning) for w in caught), \
        [str(w.message) for w in caught]
    assert np.all(np.isfinite(result.frequencies_hz)) and result.equilibrium_kind == "deformed"
    if result.eigenvalues is not None:
        assert np.all(np.isfinite(result.eigenvalues))
