"""Bearing and bridge partial models (modelassess_bridge.bridges)."""

from __future__ import annotations

import dataclasses
import math
import pickle

import numpy as np
import pytest

from modelassess_bridge.bridges import (
    ElastomericBearing,
    ElastomericBearingEN1337,
    EulerBernoulliBeam,
    PinnedBearing,
)

# --- bearings --------------------------------------------------------------------------------------------------


def test_pinned_and_thesis_elastomeric_springs():
    assert PinnedBearing().springs() == (math.inf, 0.0)
    assert ElastomericBearing().springs() == (2e9, 1e6)  # thesis §4.2.1
    for cls in (PinnedBearing, ElastomericBearing, ElastomericBearingEN1337):
        assert cls.model_class == "bearing"
        cls().check()
    assert {PinnedBearing.name, ElastomericBearing.name, ElastomericBearingEN1337.name} == {
        "pinned", "elastomeric", "elastomeric_en1337"}
    with pytest.raises(ValueError, match="vertical_stiffness"):
        ElastomericBearing(vertical_stiffness=0.0).check()


def test_en1337_springs_of_the_default_bearing_by_hand():
    b = ElastomericBearingEN1337()
    # 400 x 600 mm bearing, plates 390 x 590 mm, four 12 mm layers, G = 0.9 MPa, E_b = 2000 MPa
    a_, b_, t, n, G, Eb = 0.39, 0.59, 0.012, 4, 0.9e6, 2000e6
    area, thickness = 0.40 * 0.60, n * t
    S = a_ * b_ / (2 * (a_ + b_) * t)  # eq. 3.39
    kv = area / (thickness * (1 / (5 * G * S**2) + 1 / Eb))  # eq. 3.38
    ks = 75.3 + (70.8 - 75.3) * (b_ / a_ - 1.5) / 0.5
    kr = G * a_**5 * b_ / (n * t**3 * ks)  # eq. 3.40
    assert b.shape_factor() == pytest.approx(S, rel=1e-12) == pytest.approx(9.7832, abs=1e-4)
    assert b.ks() == pytest.approx(ks, rel=1e-12) == pytest.approx(75.185, abs=1e-3)
    kv_b, kr_b = b.springs()
    assert kv_b == pytest.approx(kv, rel=1e-12) == pytest.approx(1.772e9, rel=1e-3)
    assert kr_b == pytest.approx(kr, rel=1e-12) == pytest.approx(9.219e6, rel=1e-3)


@pytest.mark.parametrize("ratio, ks", [(1.0, 86.2), (1.5, 75.3), (2.0, 70.8), (1.25, (86.2 + 75.3) / 2),
                                       (10.0, 60.0), (25.0, 60.0)])
def test_restoring_moment_factor_interpolation(ratio, ks):
    b = ElastomericBearingEN1337(effective_width=0.3, effective_length=0.3 * ratio)
    b.check()
    assert b.ks() == pytest.approx(ks, rel=1e-12)


def test_restoring_moment_factor_given_or_out_of_table():
    with pytest.raises(ValueError, match="b'/a'"):
        ElastomericBearingEN1337(effective_width=0.5, effective_length=0.3).check()
    given = ElastomericBearingEN1337(effective_width=0.5, effective_length=0.3, restoring_moment_factor=100.0)
    given.check()
    assert given.ks() == 100.0


def test_en1337_springs_are_vectorised_over_samples():
    b = ElastomericBearingEN1337(n_layers=np.array([4, 8]), shear_modulus=np.array([0.9e6, 0.9e6]))
    kv, kr = b.springs()
    single = ElastomericBearingEN1337().springs()
    np.testing.assert_allclose(kv, [single[0], single[0] / 2])
    np.testing.assert_allclose(kr, [single[1], single[1] / 2])


# --- bridge ----------------------------------------------------------------------------------------------------


def test_defaults_are_pirton_lane_and_presets_load():
    default = EulerBernoulliBeam()
    assert dataclasses.replace(default, **EulerBernoulliBeam.presets["pirton_lane"]) == default
    expected_f1 = {"pirton_lane": 3.181, "deibuel": 2.878}
    for name, values in EulerBernoulliBeam.presets.items():
        bridge = EulerBernoulliBeam(**values)
        bridge.check()
        assert bridge.modal_basis(PinnedBearing()).frequencies_hz[0] == pytest.approx(expected_f1[name], abs=1e-3)
    deibuel = EulerBernoulliBeam(**EulerBernoulliBeam.presets["deibuel"])
    assert deibuel.total_length() == 110.0
    np.testing.assert_array_equal(deibuel.support_positions(), [0.0, 37.0, 78.0, 110.0])


def test_evaluation_point():
    assert EulerBernoulliBeam().evaluation_x() == 20.0
    assert EulerBernoulliBeam(spans=(37.0, 41.0, 32.0)).evaluation_x() == 18.5
    assert EulerBernoulliBeam(spans=(37.0, 41.0, 32.0), evaluation_point=57.5).evaluation_x() == 57.5
    with pytest.raises(ValueError, match="evaluation_point"):
        EulerBernoulliBeam(evaluation_point=41.0).check()


def test_consistency_checks():
    with pytest.raises(ValueError, match="n_modes"):
        EulerBernoulliBeam(n_modes=10, elements_per_span=4).check()
    with pytest.raises(ValueError, match="damping_model"):
        EulerBernoulliBeam(damping_model="hysteretic").check()
    with pytest.raises(ValueError, match="spans"):
        EulerBernoulliBeam(spans=(40.0, -1.0)).check()


def test_modal_basis_uses_the_bearing_springs_and_is_cached():
    bridge = EulerBernoulliBeam(**EulerBernoulliBeam.presets["deibuel"])
    pin = bridge.modal_basis(PinnedBearing())
    elastic = bridge.modal_basis(ElastomericBearing())
    assert elastic.frequencies_hz[0] < pin.frequencies_hz[0]
    assert bridge.modal_basis(ElastomericBearing()) is elastic
    assert pin.n_modes == 10
    assert np.all(pin.shape(bridge.support_positions()) == 0)  # rigid pins
    assert np.all(elastic.shape(bridge.support_positions()) != 0)  # springs deflect
    with pytest.raises(TypeError, match="row"):
        dataclasses.replace(bridge, bending_stiffness=np.array([1e11, 2e11])).modal_basis(PinnedBearing())
    with pytest.raises(TypeError, match="array"):
        bridge.modal_basis(ElastomericBearing(vertical_stiffness=np.array([1e9, 2e9])))


def test_modal_and_rayleigh_damping():
    omega = EulerBernoulliBeam().modal_basis(PinnedBearing()).omega
    modal = EulerBernoulliBeam(damping_ratio=0.03).modal_damping(omega)
    np.testing.assert_array_equal(modal, np.full(10, 0.03))
    rayleigh = EulerBernoulliBeam(damping_model="rayleigh").modal_damping(omega)
    np.testing.assert_allclose(rayleigh[:2], 0.02, rtol=1e-12)
    assert np.all(np.diff(rayleigh[1:]) > 0) and rayleigh[-1] > 0.3  # eq. 3.11: ζ grows ~ linearly in ω
    batched = EulerBernoulliBeam(damping_ratio=np.array([0.01, 0.02]), damping_model="rayleigh").modal_damping(omega)
    assert batched.shape == (2, 10)
    np.testing.assert_allclose(batched[:, :2], [[0.01, 0.01], [0.02, 0.02]])


def test_partial_models_pickle():
    for model in (EulerBernoulliBeam(), ElastomericBearingEN1337(), PinnedBearing()):
        assert pickle.loads(pickle.dumps(model)) == model
    basis = EulerBernoulliBeam().modal_basis(PinnedBearing())
    np.testing.assert_array_equal(pickle.loads(pickle.dumps(basis)).modes, basis.modes)
