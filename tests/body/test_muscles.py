"""Brown-type muscle model: shapes of F_L, F_V, F_P; the compiled kernel matches the reference."""

import numpy as np
import pytest

from neurodsl.body.muscles import MuscleModel, force_length, force_velocity, passive_force


def test_force_length_peaks_at_L_opt():
    lnorm = np.linspace(0.5, 1.7, 12001)
    fl = force_length(lnorm)
    assert lnorm[np.argmax(fl)] == pytest.approx(1.0, abs=1e-3)
    assert force_length(1.0) == pytest.approx(1.0)
    assert np.all(fl <= 1.0 + 1e-12)
    assert force_length(0.6) < 0.7 and force_length(1.6) < 0.7


def test_force_velocity_branches():
    for lnorm in (0.8, 1.0, 1.2):
        assert force_velocity(0.0, lnorm) == pytest.approx(1.0)
        v_short = np.linspace(-7.0, -1e-3, 50)
        v_long = np.linspace(1e-3, 5.0, 50)
        assert np.all(force_velocity(v_short, lnorm) < 1.0)
        assert np.all(force_velocity(v_long, lnorm) > 1.0)
        assert np.all(np.diff(force_velocity(np.linspace(-7, 5, 200), lnorm)) > 0)  # monotone
    assert force_velocity(-7.39) == pytest.approx(0.0, abs=1e-12)
    assert force_velocity(-20.0) == 0.0  # beyond V_max: no force


def test_passive_zero_below_equilibrium_and_rising_above():
    k1 = 0.01
    below = np.linspace(0.5, 0.9 - 7 * k1, 50)
    assert np.all(passive_force(below, 0.2, 0.9, k1) < 1e-3 * 0.2)
    above = np.linspace(0.9, 1.5, 50)
    fp = passive_force(above, 0.2, 0.9, k1)
    assert np.all(np.diff(fp) > 0)
    # slope k_stiff/k1 well above l_eq
    assert (fp[-1] - fp[-2]) / (above[-1] - above[-2]) == pytest.approx(0.2 / k1, rel=1e-3)
    # stiffer with k_stiff, later with l_eq
    assert passive_force(1.0, 0.4, 0.9, k1) > passive_force(1.0, 0.2, 0.9, k1)
    assert passive_force(1.0, 0.2, 0.95, k1) < passive_force(1.0, 0.2, 0.9, k1)


def test_kernel_matches_reference(spec):
    mm = MuscleModel(spec)
    rng = np.random.default_rng(1)
    L = mm.L_opt * rng.uniform(0.5, 1.7, mm.n)
    V = mm.L_opt * rng.uniform(-8, 6, mm.n)
    a = rng.uniform(0, 1, mm.n)
    mm.set_excitation(a)
    ctrl = np.zeros(mm.n)
    total = mm.step(L, V, ctrl)
    F = mm.force.copy()
    assert total == pytest.approx(F.sum())
    assert np.allclose(F, mm.forces(L, V, a), rtol=1e-12, atol=1e-9)
    assert np.allclose(ctrl, -F)
    assert np.all(F >= 0)


def test_output_gain_lambda_scales_active_force(spec):
    mm = MuscleModel(spec)
    L, V = mm.L_opt * 1.0, np.zeros(mm.n)
    mm.lam[:] = 1.0
    f1 = mm.forces(L, V, 0.5) - mm.forces(L, V, 0.0)
    mm.lam[:] = 2.0
    f2 = mm.forces(L, V, 0.5) - mm.forces(L, V, 0.0)
    assert np.allclose(f2, 2 * f1)
    # active force at L_opt, v = 0, a = 1 equals λ·F_max
    mm.lam[:] = 1.0
    assert np.allclose(mm.forces(L, V, 1.0) - mm.forces(L, V, 0.0), mm.F_max)


def test_activation_dynamics(spec):
    s = spec.model_copy(deep=True)
    s.muscle_model.tau_act = 20.0  # ms
    s.muscle_model.tau_deact = 40.0
    mm = MuscleModel(s, dt=0.001)
    L, V, c = mm.L_opt.copy(), np.zeros(mm.n), np.zeros(mm.n)
    mm.set_excitation(1.0)
    for _ in range(20):
        mm.step(L, V, c)
    assert mm.act[0] == pytest.approx(1 - np.exp(-1), rel=1e-9)
    mm.set_excitation(0.0)
    for _ in range(40):
        mm.step(L, V, c)
    assert mm.act[0] == pytest.approx((1 - np.exp(-1)) * np.exp(-1), rel=1e-9)
    # instantaneous by default, and excitation is clipped to [0, 1]
    mm0 = MuscleModel(spec)
    mm0.set_excitation(np.linspace(-1, 2, mm0.n))
    mm0.step(L, V, c)
    assert np.all((mm0.act >= 0) & (mm0.act <= 1))
    assert mm0.act[mm0.n // 2] == pytest.approx(np.clip(np.linspace(-1, 2, mm0.n), 0, 1)[mm0.n // 2])


def test_muscle_index_and_set_params(spec):
    from neurodsl.core.errors import SpecError

    mm = MuscleModel(spec)
    assert list(mm.index(["LH.IP", "RF.TRI"])) == [12, 11]
    with pytest.raises(SpecError, match="unknown muscle 'LH.IPP'; did you mean 'LH.IP'"):
        mm.index(["LH.IPP"], where=("net.yaml", 3, 4, ("motors", "Mn1")))
    idx = mm.set_params("*.IP", F_max=80.0)
    assert [mm.names[i] for i in idx] == ["LH.IP", "RH.IP"]
    assert np.all(mm.F_max[idx] == 80.0)
    mm.set_params("*", k_stiff=0.3, l_eq=0.95, **{"lambda": 1.2})
    assert np.all(mm.k_stiff == 0.3) and np.all(mm.l_eq == 0.95) and np.all(mm.lam == 1.2)
    mm.set_params("LH.*", L_opt=0.1)
    assert np.allclose(mm.L_opt[12:18], 0.1)
    with pytest.raises(SpecError, match="no muscle matches"):
        mm.set_params("XX.*", F_max=1.0)
    with pytest.raises(SpecError, match="did you mean 'k_stiff'"):
        mm.set_params("*", k_stif=1.0)


def test_forces_agree_with_the_kernel_after_set_constant_and_set_params(spec):
    """forces() reads the model's current constants and rows, as the kernel does: after
    set_constant("k1", …) and set_params the two still agree (forces() once read the body spec's
    constants)."""
    mm = MuscleModel(spec)
    mm.set_constant("k1", 0.05)
    mm.set_constant("V_max", -6.0)
    mm.set_params("*.IP", k_stiff=0.7, l_eq=0.85, lam=1.3)
    rng = np.random.default_rng(2)
    L = mm.L_opt * rng.uniform(0.7, 1.4, mm.n)
    V = mm.L_opt * rng.uniform(-6, 4, mm.n)
    a = rng.uniform(0, 1, mm.n)
    mm.set_excitation(a)
    mm.step(L, V, np.zeros(mm.n))
    assert mm.constant("k1") == 0.05
    assert np.allclose(mm.force, mm.forces(L, V, a), rtol=1e-12, atol=1e-9)
    plain = MuscleModel(spec)
    assert not np.allclose(plain.forces(L, V, a), mm.forces(L, V, a))


def test_the_rows_are_named_as_parameter_names_says(spec):
    from neurodsl.body.muscles import PARAMETER_NAMES

    mm = MuscleModel(spec)
    for name, value in (("F_max", 123.0), ("k_stiff", 0.3), ("l_eq", 0.9), ("lambda", 1.7)):
        mm.set_params("LH.IP", **{name: value})
        assert mm.P[PARAMETER_NAMES.index(name), mm.index(["LH.IP"])[0]] == value
    mm.set_params("LH.IP", L_opt=0.05)
    assert mm.L_opt[mm.index(["LH.IP"])[0]] == pytest.approx(0.05)
    assert mm.inv_L_opt.base is mm.P or mm.inv_L_opt.base is mm.P.base  # a view of P


def test_the_language_sets_the_parameters_the_muscle_model_has():
    """lang/schema's body.muscles Literal and body.muscle_model Literal are the muscle model's
    NETWORK_PARAMETERS and NETWORK_CONSTANTS (the language may not import body: this holds them)."""
    import typing

    from neurodsl.body.muscles import CONSTANT_NAMES, NETWORK_CONSTANTS, NETWORK_PARAMETERS, PARAMETER_NAMES
    from neurodsl.lang.schema import BodyBindingSpec

    def literal(field):
        """The keys a field's Literal allows (found by walking its annotation)."""
        todo = [BodyBindingSpec.model_fields[field].annotation]
        while todo:
            ann = todo.pop(0)
            if typing.get_origin(ann) is typing.Literal:
                return set(typing.get_args(ann))
            todo += list(typing.get_args(ann))
        raise AssertionError(f"{field}: no Literal")

    assert literal("muscles") == set(NETWORK_PARAMETERS) <= set(PARAMETER_NAMES)
    assert literal("muscle_model") == set(NETWORK_CONSTANTS) <= set(CONSTANT_NAMES)
