"""The components of the blade's motion and the one each element degree of freedom belongs to."""
from __future__ import annotations

COMPONENTS = ("flap", "lag", "torsion", "elongation")
# Element-local DOF name prefixes of each component (symblade.theory.interpolation).
_COMPONENT_DOFS = {"flap": ("w_", "dw_", "gamma_z_"), "lag": ("v_", "dv_", "gamma_y_"),
                   "torsion": ("phi_",), "elongation": ("u_",)}


def component_of_dof(name: str) -> str:
    for component, prefixes in _COMPONENT_DOFS.items():
        if any(name.startswith(p) for p in prefixes):
            return component
    raise ValueError(f"unknown degree of freedom {name!r}")
