"""Mode-shape geometry and files: node positions, scaling, PNG/GIF/GLB output."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from PIL import Image

from h9 import build, config, geometry, plots
from h9.analysis import analyse


@pytest.fixture(scope="module")
def blade():
    cfg = config.load("blade_articulated")
    system = build.linear_system(cfg, 6.0)
    return cfg, system, analyse(system, "frozen", 10)


def test_undeformed_blade_lies_on_the_radius(blade):
    cfg, system, modes = blade
    s = geometry.deformed(system, modes.shapes[:, 2], 0.0, 0.0)
    (b,) = s.blades
    np.testing.assert_allclose(b[:, 1:], 0.0)
    assert b[0, 0] == 0.0 and b[-1, 0] == pytest.approx(cfg.blade.length_m)


def test_deformation_follows_the_node_dofs(blade):
    """Phase 0 shows Re(shape); a quarter period later Im(shape); the largest translation is the
    requested size."""
    _, system, modes = blade
    shape = modes.shapes[:, 2]
    scale = geometry.displacement_scale(system, shape, 0.5)
    tip = max(i for i, lab in enumerate(system.dof_labels) if lab.endswith(".w"))
    for phase, part in ((0.0, np.real), (-np.pi / 2, np.imag)):
        (b,) = geometry.deformed(system, shape, phase, scale).blades
        assert b[-1, 2] == pytest.approx(scale * part(shape[tip]), abs=1e-12)
    (b,) = geometry.deformed(system, shape, 0.0, scale).blades
    radial = np.array(system.dof_position_m[[i for i, lab in enumerate(system.dof_labels) if lab.endswith(".u")]])
    disp = np.abs(b[1:] - np.column_stack([radial, 0 * radial, 0 * radial]))
    assert np.max(disp) <= 0.5 + 1e-12


def test_mode_shape_files(blade, tmp_path):
    cfg, system, modes = blade
    png, gif, glb = plots.mode_shape_files(cfg, system, modes, 1, tmp_path, frames=3)
    assert Image.open(png).size[0] > 300
    with Image.open(gif) as im:
        assert im.n_frames == 3
    scene = trimesh.load(glb)
    # deformed and ghost: a tube segment per element (hub centre to the free nodes) plus the hub
    assert len(scene.geometry) == 2 * (cfg.blade.n_elements + 1)
