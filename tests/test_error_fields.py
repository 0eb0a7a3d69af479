"""Per-particle error fields in the particle output (thesis 5.5.2): density_error and divergence."""
import xml.etree.ElementTree as ET

import numpy as np

from ispher.simulation import Simulation


def test_error_fields_are_written_and_average_to_the_diagnostics(make_tank, tmp_path):
    case = make_tank(d0=0.05, end=0.02, output={"interval": 0.01, "format": "xdmf"})
    sim = Simulation(case, out_dir=tmp_path, progress=False)
    assert sim.run().status == "ok"
    fields = sim.error_fields()
    P = sim.particles
    nf = P.n_fluid
    inner = ~P.free_surface[:nf]
    # E_den and E_div (thesis 4.2, 5.3) are the means of these fields over the inner fluid particles
    assert np.isclose(np.abs(fields["density_error"][:nf][inner]).mean(), sim.diag["E_den"][-1], rtol=1e-10)
    assert np.isclose(np.abs(fields["divergence"][:nf][inner]).mean(), sim.diag["E_div"][-1], rtol=1e-10)
    assert np.allclose(fields["density_error"][:P.n_centre], P.rho[:P.n_centre] / case.fluid.density - 1.0)
    assert np.all(fields["density_error"][P.n_centre:] == 0.0) and len(fields["divergence"]) == P.n
    names = {a.get("Name") for a in ET.parse(tmp_path / "particles.xdmf").getroot().iter("Attribute")}
    assert {"density_error", "divergence", "pressure"} <= names
