"""Without bending rotary inertia symblade's beam is the Euler-Bernoulli beam of BModes-like
codes: the untwisted, offset-free variant of BModes' sample blade (Test01) at rest against
pybmodes, each on a converged mesh."""
import re
import warnings

import numpy as np
import pytest

import symblade

pybmodes_models = pytest.importorskip("pybmodes.models", reason="pybmodes: pip install pybmodes")

N_MODES = 12


def _untwisted_offset_free_at_rest(folder):
    """Test01 with rot_rpm 0, and str_tw, tw_iner and the three chordwise offsets set to 0."""
    main = symblade.data_path("Test01_nonunif_blade.bmi").read_text()
    main, count = re.subn(r"^60\.0(\s+rot_rpm:)", r"0.0\1", main, flags=re.M)
    assert count == 1
    (folder / "Test01_untwisted.bmi").write_text(main)
    lines = symblade.data_path("blade_sec_props.dat").read_text().splitlines()
    header = next(i for i, line in enumerate(lines) if line.split()[:1] == ["sec_loc"])
    names = lines[header].split()
    rows = 0
    for i in range(header + 2, len(lines)):
        values = dict(zip(names, lines[i].split()))
        if len(values) == len(names):
            for name in ("str_tw", "tw_iner", "cg_offst", "sc_offst", "tc_offst"):
                values[name] = "0.0"
            lines[i] = "  ".join(values[name] for name in names)
            rows += 1
    assert rows == 21
    (folder / "blade_sec_props.dat").write_text("\n".join(lines) + "\n")
    return folder / "Test01_untwisted.bmi"


def test_without_rotary_inertia_symblade_is_pybmodes_on_the_untwisted_sample_blade(tmp_path):
    path = _untwisted_offset_free_at_rest(tmp_path)
    case = symblade.read_bmodes(path)
    assert case.rotor_speed_hz == 0.0 and case.blade.section.sections[0].pitch_deg == 0.0
    ours = symblade.solve(case.blade, 0.0, 128, N_MODES, coriolis=False, rotary_inertia=False)
    finer = symblade.solve(case.blade, 0.0, 256, N_MODES, coriolis=False, rotary_inertia=False)
    assert np.abs(ours.frequencies_hz / finer.frequencies_hz - 1).max() < 1e-4  # converged
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # pybmodes' notes on re-gridding a tabulated deck
        theirs = pybmodes_models.RotatingBlade(path, n_nodes=201).run(n_modes=N_MODES,
                                                                       check_model=False)
    reference = np.asarray(theirs.frequencies[:N_MODES], dtype=float)
    assert np.all(np.abs(ours.frequencies_hz / reference - 1) < 0.003)
    # the bending rotary inertia matters here: with it every bending mode is lower
    with_rotary = symblade.solve(case.blade, 0.0, 128, N_MODES, coriolis=False)
    bending = np.array(["Tors" not in label for label in ours.labels])
    assert np.all(with_rotary.frequencies_hz[bending] < ours.frequencies_hz[bending])
