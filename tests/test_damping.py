"""Structural damping (symblade.Damping) and the sparse state-space eigen-solver against closed
forms: C = alpha M + beta K on an undamped M, K system gives every mode
zeta = alpha / (2 omega) + beta omega / 2 with omega its undamped natural frequency and |lambda|
= omega; the per-direction coefficients on a section whose directions decouple; the sparse solver
against the dense companion form; zero damping changes nothing."""
import dataclasses
import math
import warnings

import numpy as np
import pytest

import symblade
from symblade.analysis.modal import log_decrements
from symblade.fem.assembly import assemble
from symblade.fem import damping_matrix as damping_matrix_module
from symblade.fem.damping_matrix import damping_matrix

HTC = symblade.data_path("DTU_10MW_RWT.htc")


def damped(blade, damping):
    return dataclasses.replace(blade, damping=damping)


@pytest.fixture(scope="module")
def offsets_blade():
    return symblade.princeton_blade("IV")  # offsets of M, N, S and 15 deg pitch: all coupled


@pytest.fixture(scope="module")
def undamped_at_rest(offsets_blade):
    return symblade.solve(offsets_blade, 0.0, 24, 10)


def test_stiffness_proportional_damping_gives_beta_omega_over_two(offsets_blade,
                                                                   undamped_at_rest):
    beta = 2e-4
    result = symblade.solve(damped(offsets_blade, symblade.Damping.rayleigh(stiffness=beta)),
                            0.0, 24, 10)
    assert result.method.startswith("sparse-state-space")
    omega = 2 * math.pi * undamped_at_rest.frequencies_hz
    np.testing.assert_allclose(result.natural_frequencies_hz, undamped_at_rest.frequencies_hz,
                               rtol=1e-9)
    np.testing.assert_allclose(result.damping_ratios, beta * omega / 2, rtol=1e-6)
    zeta = result.damping_ratios
    np.testing.assert_allclose(result.frequencies_hz,
                               undamped_at_rest.frequencies_hz * np.sqrt(1 - zeta**2), rtol=1e-9)


def test_rayleigh_damping_gives_alpha_over_two_omega_plus_beta_omega_over_two(
        offsets_blade, undamped_at_rest):
    alpha, beta = 0.8, 5e-5
    result = symblade.solve(damped(offsets_blade, symblade.Damping.rayleigh(alpha, beta)),
                            0.0, 24, 10)
    omega = 2 * math.pi * undamped_at_rest.frequencies_hz
    np.testing.assert_allclose(result.damping_ratios, alpha / (2 * omega) + beta * omega / 2,
                               rtol=1e-6)
    np.testing.assert_allclose(result.natural_frequencies_hz, undamped_at_rest.frequencies_hz,
                               rtol=1e-9)


def test_hawc2_coefficients_damp_the_chordwise_flapwise_and_torsional_motion_apart():
    # the paper's blade I: no offsets, no pitch, so flap, lag, torsion and extension decouple and
    # each mode is damped by its own direction's coefficient alone (Kx lag, Ky flap, Kz torsion)
    blade = symblade.princeton_blade("I")
    undamped = symblade.solve(blade, 0.0, 24, 10)
    coefficients = {"Lag": 3e-4, "Flap": 1e-4, "Tors": 5e-5}
    damping = symblade.Damping.hawc2(stiffness=(coefficients["Lag"], coefficients["Flap"],
                                                coefficients["Tors"]))
    result = symblade.solve(damped(blade, damping), 0.0, 24, 10)
    assert result.labels == undamped.labels
    kinds = [label.split()[1] for label in result.labels]
    assert {"Lag", "Flap", "Tors"} <= set(kinds)
    beta = np.array([coefficients[k] for k in kinds])
    omega = 2 * math.pi * undamped.frequencies_hz
    np.testing.assert_allclose(result.damping_ratios, beta * omega / 2, rtol=1e-6)


def test_the_sparse_damped_solve_equals_the_dense_general_solver(offsets_blade):
    blade = damped(offsets_blade, symblade.Damping.hawc2(mass=(0.3, 0.3, 0.3),
                                                         stiffness=(4e-4, 1e-4, 2e-5)))
    sparse = symblade.solve(blade, 6.0, 16, 10, method="sparse")
    dense = symblade.solve(blade, 6.0, 16, 10, method="general")
    assert sparse.method.startswith("sparse-state-space") and dense.method == "general-dense"

    def eigenvalues(result):
        omega = 2 * math.pi * result.natural_frequencies_hz
        return -result.damping_ratios * omega + 2j * math.pi * result.frequencies_hz

    scale = np.abs(eigenvalues(dense))
    assert np.max(np.abs(eigenvalues(sparse) - eigenvalues(dense)) / scale) < 1e-8
    assert np.all(sparse.damping_ratios > 0)
    shapes_agree = np.abs(np.einsum("mnc,mnc->m", sparse.mode_shapes.conj(), dense.mode_shapes))
    norms = np.linalg.norm(sparse.mode_shapes.reshape(10, -1), axis=1) * \
        np.linalg.norm(dense.mode_shapes.reshape(10, -1), axis=1)
    np.testing.assert_allclose(shapes_agree / norms, 1.0, atol=1e-7)


@pytest.mark.parametrize("zero", [symblade.Damping.rayleigh(),
                                  symblade.Damping.hawc2((0, 0, 0), (0, 0, 0))])
def test_zero_damping_is_no_damping_bit_for_bit(offsets_blade, zero):
    plain = symblade.solve(offsets_blade, 6.0, 64, 12)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with_zero = symblade.solve(damped(offsets_blade, zero), 6.0, 64, 12)
    assert with_zero.method == plain.method
    assert np.array_equal(with_zero.frequencies_hz, plain.frequencies_hz)
    assert np.array_equal(with_zero.vectors, plain.vectors)
    assert np.array_equal(with_zero.natural_frequencies_hz, plain.frequencies_hz)
    assert not with_zero.damping_ratios.any() and not with_zero.damped


def test_a_damped_solve_on_4096_elements():
    beta = 1e-4
    blade = damped(symblade.princeton_blade("I"), symblade.Damping.rayleigh(stiffness=beta))
    result = symblade.solve(blade, 0.0, 4096, 4)
    assert result.method.startswith("sparse-state-space")
    omega = 2 * math.pi * result.natural_frequencies_hz
    # zeta = -Re(lambda) / |lambda|: its error is that of lambda relative to |lambda|, measured
    # 4e-10 on the first mode (zeta 2e-4), 1e-11 on the others
    np.testing.assert_allclose(result.damping_ratios, beta * omega / 2, rtol=0, atol=1e-9)
    coarse = symblade.solve(blade, 0.0, 256, 4)
    np.testing.assert_allclose(result.natural_frequencies_hz, coarse.natural_frequencies_hz,
                               rtol=1e-6)


def test_the_strain_damping_product_in_deformation_coordinates_is_the_band_product():
    section = dataclasses.replace(symblade.princeton_blade("IV").section,
                                  GA_flap=2e8, GA_lag=3e8)  # shear strains as internal values
    blade = symblade.Blade(8.0, section, damping=symblade.Damping.hawc2(stiffness=(3e-4, 1e-4,
                                                                                   2e-5)),
                           root=symblade.Root(flap_rotation=5e6))
    matrices = assemble(blade, 8, 3)
    damping = damping_matrix(blade, matrices)
    rng = np.random.default_rng(1)
    q = rng.standard_normal(matrices.n_dofs)
    band = damping.strain @ q
    scale = np.abs(band).max()
    assert np.abs(damping.strain_times(q) - band).max() < 1e-12 * scale
    block = rng.standard_normal((matrices.n_dofs, 3)) + 1j * rng.standard_normal((matrices.n_dofs, 3))
    assert np.abs(damping.strain_times(block) - damping.strain.toarray() @ block).max() < \
        1e-12 * np.abs(damping.strain.toarray() @ block).max()


def test_the_strain_damping_is_kept_by_value_and_a_changed_damping_builds_its_own():
    blade = damped(symblade.princeton_blade("IV"), symblade.Damping.hawc2(stiffness=(4e-4, 1e-4,
                                                                                     2e-5)))
    matrices = assemble(blade, 6, 3)
    kept = damping_matrix(blade, matrices)
    again = damping_matrix(damped(symblade.princeton_blade("IV"), symblade.Damping.hawc2(
        stiffness=(4e-4, 1e-4, 2e-5))), matrices)
    assert again.clamped is kept.clamped and again.strain.upper is kept.strain.upper
    stiffer = damped(blade, symblade.Damping.hawc2(stiffness=(8e-4, 1e-4, 2e-5)))
    other = damping_matrix(stiffer, matrices)
    assert other.clamped is not kept.clamped
    assert not np.allclose(other.strain.upper, kept.strain.upper)
    damping_matrix_module.STRAIN_PARTS.clear()
    fresh = damping_matrix(stiffer, matrices)
    np.testing.assert_array_equal(fresh.clamped, other.clamped)
    np.testing.assert_array_equal(fresh.strain.upper, other.strain.upper)


def test_the_modes_about_the_deformed_state_carry_the_damping():
    # at rest the deformed state is the reference, where the scaled strain energy's Hessian is
    # beta K_T: zeta = beta |lambda| / 2 exactly on the geometrically exact element too
    beta = 2e-4
    blade = damped(symblade.princeton_blade("III"), symblade.Damping.rayleigh(0.5, beta))
    result = symblade.solve(blade, 0.0, 16, 6, equilibrium="deformed")
    assert result.equilibrium_kind == "deformed"
    omega = 2 * math.pi * result.natural_frequencies_hz
    np.testing.assert_allclose(result.damping_ratios, 0.5 / (2 * omega) + beta * omega / 2,
                               rtol=1e-6)


def test_the_logarithmic_decrement_is_the_decay_over_one_damped_period():
    zeta = np.array([0.0, 0.01, 0.3, 1.0])
    # x(t + T_d) / x(t) = exp(-zeta omega_n T_d), T_d = 2 pi / (omega_n sqrt(1 - zeta^2))
    expected = [zeta[i] * 2 * math.pi / math.sqrt(1 - zeta[i]**2) for i in range(3)]
    np.testing.assert_allclose(log_decrements(zeta)[:3], expected, rtol=1e-15)
    assert log_decrements(zeta)[3] == math.inf


def test_the_htc_damping_reaches_the_blade():
    axis = symblade.read_hawc2_htc(HTC)
    expected = symblade.Damping.hawc2(mass=(0.0, 0.0, 0.0), stiffness=(1.53e-3, 2.55e-3, 3.3e-4))
    assert axis.damping == expected and axis.blade().damping == expected
    assert axis.blade().straightened().damping == expected


def _edited(tmp_path, old, new):
    text = HTC.read_text()
    assert old in text
    path = tmp_path / "model.htc"
    path.write_text(text.replace(old, new, 1))
    return path


POSDEF = "damping_posdef   0.0 0.0 0.0 1.53e-3 2.55e-3 3.3e-4 ;"


@pytest.mark.parametrize("new, expected", [
    ("damping_posdef 0.0 0.0 0.0 1.53e-3 2.55e-3 ;", "needs 6 values"),
    ("damping_posdef 0.0 0.0 0.0 -1.53e-3 2.55e-3 3.3e-4 ;", "non-negative"),
    ("damping_posdef 0.1 0.2 0.0 1.53e-3 2.55e-3 3.3e-4 ;", "differ"),
    (POSDEF + "\n damping_aniso 0 0 0 1e-3 1e-3 1e-3 ;", "give one damping"),
])
def test_bad_htc_damping_is_named_with_its_line(tmp_path, new, expected):
    path = _edited(tmp_path, POSDEF, new)
    with pytest.raises(symblade.InputFileError, match=expected) as error:
        symblade.read_hawc2_htc(path)
    assert "model.htc:" in str(error.value)


def test_damping_arguments_are_checked():
    with pytest.raises(symblade.InputError, match="stiffness"):
        symblade.Damping.hawc2(stiffness=(1e-3, 1e-3))
    with pytest.raises(symblade.InputError, match="rayleigh mass"):
        symblade.Damping.rayleigh(mass=-1.0)
    with pytest.raises(symblade.InputError, match="Blade.damping"):
        symblade.Blade(8.0, symblade.princeton_blade("I").section, damping=1e-3)
    blade = damped(symblade.princeton_blade("I"), symblade.Damping.rayleigh(stiffness=1e-4))
    with pytest.raises(symblade.InputError, match="method='dense'"):
        symblade.solve(blade, 0.0, 16, 4, method="dense")


def test_the_dtu_blade_at_rest_is_damped_as_hawcstab2_damps_it():
    # HAWCStab2's standstill damping ratios of the DTU 10 MW blade from the same htc
    # (CASEToolBox, casestab/tests/DTU10MW/HAWCStab2_results/blade.cmb, row 0 rad/s): first
    # flap 0.485120 %, first edge 0.472599 %, second flap 1.35813 %; modes dominated by one
    # bending direction, whose ratio is that direction's coefficient times omega / 2
    result = symblade.solve(symblade.read_hawc2_htc(HTC).blade(), 0.0, 64, 4)
    assert list(result.labels[:3]) == ["1. Flap", "1. Lag", "2. Flap"]
    np.testing.assert_allclose(result.damping_ratios[:3], [0.00485120, 0.00472599, 0.0135813],
                               rtol=0.01)


@pytest.fixture(scope="module")
def damped_fan():
    blade = damped(symblade.princeton_blade("I"), symblade.Damping.rayleigh(0.5, 1e-4))
    return symblade.fan_diagram(blade, [0.0, 3.0, 6.0], n_elements=12, n_modes=4, progress=False)


def test_a_fan_carries_the_damping_ratio_of_each_branch(damped_fan):
    fan = damped_fan
    assert fan.damped and fan.damping_ratios.shape == fan.frequencies_hz.shape
    alone = symblade.solve(fan.blade, 6.0, 12, 4 + 4)  # the fan's spare modes
    for j in range(4):
        k = int(np.argmin(np.abs(alone.frequencies_hz - fan.frequencies_hz[-1, j])))
        assert fan.damping_ratios[-1, j] == pytest.approx(alone.damping_ratios[k], rel=1e-9)
    undamped = symblade.fan_diagram(symblade.princeton_blade("I"), [0.0, 6.0], n_elements=12,
                                    n_modes=4, progress=False)
    assert not undamped.damped and not undamped.damping_ratios.any()


def test_the_campbell_plot_shows_the_damping_beside_the_frequencies(damped_fan):
    import matplotlib

    matplotlib.use("Agg")
    from symblade.reports.campbell_plot import plot_campbell

    figure = plot_campbell(damped_fan, unit="hz")
    assert len(figure.axes) == 2 and figure.axes[1].get_ylabel() == "damping ratio [%]"
    plotted = figure.axes[1].lines[0].get_ydata()
    np.testing.assert_allclose(plotted, 100 * damped_fan.damping_ratios[:, 0])
    undamped = dataclasses.replace(damped_fan, damping_ratios=np.zeros_like(
        damped_fan.frequencies_hz))
    assert len(plot_campbell(undamped, unit="hz").axes) == 1


def test_results_files_keep_the_damping(tmp_path, damped_fan):
    from symblade import results

    result = damped_fan.results[-1]
    results.write_modes_csv(result, tmp_path / "modes.csv")
    back = results.read_modes_csv(tmp_path / "modes.csv")
    np.testing.assert_array_equal(back["damping_ratio"], result.damping_ratios)
    np.testing.assert_array_equal(back["natural_frequency_hz"], result.natural_frequencies_hz)
    np.testing.assert_array_equal(back["frequency_hz"], result.frequencies_hz)
    # a file of the layout without the damping columns reads as undamped
    lines = (tmp_path / "modes.csv").read_text().splitlines()
    old = [lines[0]] + [",".join(row.split(",")[:2] + row.split(",")[4:]) for row in lines[1:]]
    (tmp_path / "old.csv").write_text("\n".join(old) + "\n")
    before = results.read_modes_csv(tmp_path / "old.csv")
    np.testing.assert_array_equal(before["natural_frequency_hz"], result.frequencies_hz)
    assert not before["damping_ratio"].any()
    results.write_netcdf(results.modes_dataset(result), tmp_path / "modes.nc")
    dataset = results.read_netcdf(tmp_path / "modes.nc")
    np.testing.assert_array_equal(dataset["damping_ratio"].values, result.damping_ratios)
    results.write_netcdf(results.fan_dataset(damped_fan), tmp_path / "fan.nc")
    np.testing.assert_array_equal(results.read_netcdf(tmp_path / "fan.nc")["damping_ratio"].values,
                                  damped_fan.damping_ratios)
    results.write_fan_csv(damped_fan, tmp_path / "fan.csv")
    rows = (tmp_path / "fan.csv").read_text().splitlines()
    assert rows[0].split(",")[3] == "damping_ratio"
    assert float(rows[1].split(",")[3]) == pytest.approx(damped_fan.damping_ratios[0, 0],
                                                         rel=1e-7)


def test_a_sweep_reports_the_damped_modes_decay_rates():
    blade = damped(symblade.princeton_blade("I"), symblade.Damping.rayleigh(0.5, 1e-4))
    table = symblade.sweep(blade, [3.0], n_elements=12, n_modes=4, progress=False)
    alone = symblade.solve(blade, 3.0, 12, 4)
    assert list(table["status"]) == ["ok"] * 4
    np.testing.assert_allclose(table["growth_rate_per_s"],
                               -alone.damping_ratios * 2 * math.pi * alone.natural_frequencies_hz,
                               rtol=1e-12)
    np.testing.assert_allclose(table["frequency_hz"], alone.frequencies_hz, rtol=1e-12)


def test_a_span_varying_blade_takes_the_damping_through_its_quadrature():
    # Rayleigh damping on a tapered, twisted blade with offsets: C = alpha M + beta Ks exactly
    root = symblade.princeton_blade("IV").section
    tip = dataclasses.replace(root, EI_flap=0.5 * root.EI_flap, EI_lag=0.6 * root.EI_lag,
                              mass_per_length=0.7 * root.mass_per_length, pitch_deg=5.0)
    blade = symblade.Blade(8.0, symblade.SectionTable((0.0, 8.0), (root, tip)))
    undamped = symblade.solve(blade, 0.0, 16, 8)
    alpha, beta = 0.4, 1e-4
    result = symblade.solve(damped(blade, symblade.Damping.rayleigh(alpha, beta)), 0.0, 16, 8)
    omega = 2 * math.pi * undamped.frequencies_hz
    np.testing.assert_allclose(result.damping_ratios, alpha / (2 * omega) + beta * omega / 2,
                               rtol=1e-6)


def test_the_multibody_chain_refuses_a_damped_blade_by_name():
    blade = damped(symblade.princeton_blade("I"), symblade.Damping.rayleigh(stiffness=1e-4))
    with pytest.raises(symblade.InputError, match="Blade.damping"):
        symblade.mbs.solve(blade, 0.0, 8, 4)
    zero = damped(symblade.princeton_blade("I"), symblade.Damping.rayleigh())
    assert symblade.mbs.solve(zero, 0.0, 8, 4).frequencies_hz.size == 4


def test_a_blade_file_holds_the_damping(tmp_path):
    from symblade.io.blade_toml import blade_toml, read_blade

    blade = damped(symblade.princeton_blade("IV"), symblade.Damping.hawc2(
        mass=(0.1, 0.1, 0.1), stiffness=(1.53e-3, 2.55e-3, 3.3e-4)))
    path = tmp_path / "damped.toml"
    path.write_text(blade_toml(blade))
    assert read_blade(path) == blade
    path.write_text(blade_toml(blade).replace("mass = [0.1, 0.1, 0.1]", "mass = [0.1, 0.2, 0.1]"))
    with pytest.raises(symblade.InputFileError, match="damped.toml: .*differ"):
        read_blade(path)


def test_the_state_space_solver_takes_a_non_symmetric_stiffness():
    # a chain of masses with springs, a non-symmetric (circulatory) coupling in K and a
    # non-symmetric D, against the dense eigenvalues of the companion matrix
    import scipy.sparse as sps

    from symblade.linalg.state_space import solve_state_space

    n = 60
    rng = np.random.default_rng(3)
    spring = sps.diags([-np.ones(n - 1), 2 * np.ones(n), -np.ones(n - 1)], [-1, 0, 1]) * 1e4
    circulatory = sps.diags([0.3e3 * np.ones(n - 1), -0.3e3 * np.ones(n - 1)], [-1, 1])
    K = (spring + circulatory).tocsc()
    M = sps.diags(1.0 + rng.random(n)).tocsc()
    D = (sps.diags(0.2 * np.ones(n)) + sps.diags([0.05 * np.ones(n - 1)], [1])).tocsr()
    pairs = solve_state_space(M, D, K, 6)
    assert pairs.method == "sparse-state-space-lu"
    Md, Dd, Kd = M.toarray(), D.toarray(), K.toarray()
    companion = np.block([[np.zeros((n, n)), np.eye(n)],
                          [-np.linalg.solve(Md, Kd), -np.linalg.solve(Md, Dd)]])
    dense = np.linalg.eigvals(companion)
    dense = dense[dense.imag >= 0]
    dense = dense[np.argsort(np.abs(dense))][:6]
    np.testing.assert_allclose(pairs.eigenvalues, dense, rtol=1e-9)
    for value, q in zip(pairs.eigenvalues, pairs.vectors.T):
        residual = (value**2 * Md + value * Dd + Kd) @ q
        assert np.linalg.norm(residual) < 1e-8 * np.linalg.norm(Kd @ q)
