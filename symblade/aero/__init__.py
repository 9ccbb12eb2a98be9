"""Section aerodynamics (chord, aerodynamic centre, polars) and blade element momentum theory."""
