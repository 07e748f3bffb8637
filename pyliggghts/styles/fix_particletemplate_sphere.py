"""fix particletemplate/sphere: the sizes and density of the spheres an insertion makes.

LIGGGHTS 3.8's template (fix_template_sphere.cpp) knows one radius style and one density style,
both ``constant``; each template has its own Park-Miller generator (its seed, checked as LIGGGHTS
checks seeds), from which a random radius or density would be drawn: with constants nothing is
drawn, but the generator's seed still takes part in fix insert's check that all seeds differ.
"""

import math

from ..deck.signature import ID, Arg, Choice, Keyword, Messages, Plain, Signature
from ..engine.random_park import RanPark, check_seed
from ..registry import style
from .base import Fix
from .fix_insert_base import Atof, Atoi

_RADIUS_MISSING = Plain("Illegal fix particletemplate/sphere command, not enough arguments")

SIGNATURE = Signature(
    "fix particletemplate/sphere",
    messages=Messages(too_few="not enough arguments", missing="not enough arguments",
                      unknown="unrecognized keyword"),
    args=(Arg("seed", Atoi(), doc="seed of the template's random generator (a prime > 10000)"),),
    keywords=(
        Keyword("atom_type", Atoi(ge=1, message="invalid atom type (must be >=1)"), default=1,
                doc="type of the atoms inserted from this template"),
        Keyword("density", (Choice("constant", message="invalid density random style"),
                            Atof(gt=0.0, message="density must be >= 0")),
                meta=("constant", "value"), doc="density of the spheres"),
        Keyword("radius", (Choice("constant", message="invalid radius random style"),
                           Atof(gt=0.0, message=Plain("Illegal fix particletemplate/sphere command, "
                                                      "radius must be >= 0"))),
                meta=("constant", "value"), missing=_RADIUS_MISSING, doc="radius of the spheres"),
        Keyword("volume_limit", Atof(gt=0.0, message="volume_limit > 0 required"), default=1e-12,
                missing="not enough arguments for 'volume_limit'",
                doc="smallest volume expectancy accepted"),
        Keyword("region", ID(), doc="region of the template (read, not used by fix insert/pack)"),
        Keyword("relative", Choice("yes", "no", message="expecting 'yes' or 'no' after 'relative'"),
                default="no", missing="not enough arguments for 'relative'", doc="accepted, no effect on spheres"),
        Keyword("additional_group", ID(), repeat="list", missing="not enough arguments for 'additional_group'",
                doc="a group the inserted atoms join too"),
    ),
    refused=("region_variable",),
)


def sphere_volume(radius):
    """4/3 pi r^3 in LIGGGHTS' order of operations (r*r*r*4*pi/3), for the same last bits."""
    return radius * radius * radius * 4.0 * math.pi / 3.0


@style("fix", "particletemplate/sphere")
class FixParticletemplateSphere(Fix):
    signature = SIGNATURE

    def __init__(self, sim, cmd):
        if len(cmd.args) < 4:
            raise cmd.error(f"Fix particletemplate/sphere (id {cmd.args[0] if cmd.args else ''}): "
                            "not enough arguments")
        super().__init__(sim, cmd)
        p = self.params
        check_seed(p.seed, cmd)
        self.seed = p.seed
        self.random_insertion = RanPark(p.seed)  # LIGGGHTS' proc-shifted generator (process 0)
        self.random_mc = RanPark(p.seed)
        self.atom_type = p.atom_type
        self.vol_limit = p.volume_limit
        if p.region is not None and p.region not in sim.regions:
            raise self.fix_error("illegal region")
        for name in p.additional_group:
            if name not in sim.groups:
                raise cmd.error("Could not find additional fix group ID")
            self.groupbit |= sim.groups[name]
        if p.density is None:
            raise self.fix_error("have to define 'density'")
        if p.radius is None:
            raise self.fix_error("have to define 'radius'")
        self.radius = p.radius[1]
        self.density = p.density[1]
        # expectancies of one sphere (constant radius and density: the values themselves)
        self.volume_expect = self.radius * self.radius * self.radius * 4.0 * math.pi / 3.0
        self.mass_expect = self.density * self.volume_expect

    # what the distribution asks of its templates (LIGGGHTS' FixTemplateSphere) -------------------
    def volexpect(self):
        if self.volume_expect < self.vol_limit:
            raise self.fix_error("Volume expectancy too small. Change 'volume_limit' "
                                 "if you are sure you know what you're doing")
        return self.volume_expect

    def massexpect(self):
        return self.mass_expect

    def min_rad(self):
        return self.radius

    def max_rad(self):
        return self.radius

    def max_r_bound(self):
        return self.radius

    def number_spheres(self):
        return 1

    def randomize(self, n):
        """Radii and densities of ``n`` spheres, drawn in LIGGGHTS' order (radius then density,
        sphere by sphere, from ``random_insertion``): constants draw nothing."""
        return [(self.radius, self.density) for _ in range(n)]

