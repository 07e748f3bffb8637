"""fix particledistribution/discrete: which template each inserted particle comes from.

As LIGGGHTS 3.8 (fix_particledistribution_discrete.cpp): the weights are mass fractions (the
``numberbased`` variant of the style name takes them as number fractions), normalised, turned
into number fractions through each template's expected mass; the templates are ordered by
expected volume, largest first (a bubble sort, which keeps equal volumes in deck order), and an
insertion takes its particles in that order.  The distribution has its own Park-Miller generator:
how many particles each template gives at an insertion is drawn from it.
"""

from ..deck.signature import Arg, Messages, Signature, Word
from ..engine.random_park import RanPark, check_seed
from ..registry import style
from .base import Fix
from .fix_insert_base import Atoi, screen

SIGNATURE = Signature(
    "fix particledistribution/discrete",
    messages=Messages(too_few="not enough arguments"),
    args=(Arg("seed", Atoi(), doc="seed of the distribution's random generator (a prime > 10000)"),
          Arg("ntemplates", Atoi(ge=1, message="illegal number of templates"), doc="number of templates")),
    rest=Arg("template-ID weight", Word(), attr="pairs",
             doc="a fix particletemplate/* ID and its weight, ntemplates times"),
    syntax="fix ID group-ID particledistribution/discrete seed ntemplates ID1 weight1 ID2 weight2 ...",
)


@style("fix", "particledistribution/discrete")
class FixParticledistributionDiscrete(Fix):
    signature = SIGNATURE

    def __init__(self, sim, cmd):
        if len(cmd.args) < 7:
            raise cmd.error(f"Fix {cmd.args[2] if len(cmd.args) > 2 else 'particledistribution/discrete'} "
                            f"(id {cmd.args[0] if cmd.args else ''}): not enough arguments")
        super().__init__(sim, cmd)
        from ..deck import numbers

        p = self.params
        self.mass_based = "numberbased" not in self.style_name
        check_seed(p.seed, cmd)
        self.seed = p.seed
        self.random = RanPark(p.seed)
        n = p.ntemplates
        pairs = p.pairs
        if len(pairs) != 2 * n:
            raise self.fix_error("# of templates does not match # of arguments")
        self.templates = []
        weights = []
        for k in range(n):
            ident, weight = pairs[2 * k], numbers.atof(pairs[2 * k + 1])
            fix = sim.find_fix(ident)
            if fix is None:
                raise self.fix_error("invalid ID for fix particletemplate provided")
            if not fix.style_name.startswith("particletemplate/"):
                raise self.fix_error("fix is not of type particletemplate")
            if weight < 0:
                raise self.fix_error("invalid weight")
            self.templates.append(fix)
            weights.append(weight)
        for i in range(n):
            for j in range(i):
                if self.templates[i] is self.templates[j]:
                    raise self.fix_error("cannot use the same template twice")
        total = 0.0
        for w in weights:
            total += w
        if abs(total - 1.0) > 0.00001:
            sim.warning("particledistribution/discrete: sum of distribution weights != 1, normalizing distribution")
        weights = [w / total for w in weights]
        if self.mass_based:
            self._print_weights("mass", weights)
            weights = [w / t.massexpect() for w, t in zip(weights, self.templates, strict=True)]
            total = 0.0
            for w in weights:
                total += w
            weights = [w / total for w in weights]
        self._print_weights("number", weights)
        self.distweight = weights
        self.volexpect = 0.0
        self.massexpect = 0.0
        for t, w in zip(self.templates, weights, strict=True):
            self.volexpect += t.volexpect() * w
            self.massexpect += t.massexpect() * w
        self.maxtype = max(t.atom_type for t in self.templates)
        self.mintype = min(t.atom_type for t in self.templates)
        self.maxnspheres = max(t.number_spheres() for t in self.templates)
        # largest expected volume first; LIGGGHTS' bubble sort (stable for equal volumes)
        order = list(range(n))
        swapped, left = True, n
        while swapped and left > 0:
            swapped = False
            for i in range(n - 1):
                if self.templates[order[i]].volexpect() < self.templates[order[i + 1]].volexpect():
                    order[i], order[i + 1] = order[i + 1], order[i]
                    swapped = True
            left -= 1
        self.distorder = order
        self.maxrbound = max(0.0, max(t.max_r_bound() for t in self.templates))
        self.maxrad = max(0.0, max(t.max_rad() for t in self.templates))
        self.minrad = min(1000.0, min(t.min_rad() for t in self.templates))

    def _print_weights(self, what, weights):
        """LIGGGHTS' screen lines of the distribution (screen only, not the log)."""
        lines = [f"Fix particledistribution/discrete (id {self.id}): distribution based on {what}%:"]
        for t, w in zip(self.templates, weights, strict=True):
            lines.append(f"    {t.id}: d={2.0 * t.max_r_bound():e} (max. bounding sphere) {what}%={100.0 * w:f}%")
        screen(self.sim, "\n".join(lines))

    # what fix insert asks of its distribution -----------------------------------------------------
    def max_type(self):
        return self.maxtype

    def min_type(self):
        return self.mintype

    def max_r_bound(self):
        return self.maxrbound

    def max_rad(self, atom_type):
        out = 0.0
        for t in self.templates:
            if t.atom_type == atom_type and t.max_rad() > out:
                out = t.max_rad()
        return out

    def min_rad(self, atom_type):
        out = 1000.0
        for t in self.templates:
            if t.atom_type == atom_type and t.min_rad() < out:
                out = t.min_rad()
        return out

    def random_state(self):
        return self.random.seed

    def randomize_list(self, ntotal, insert_groupbit, exact_number):
        """The particles of one insertion, largest templates first: a list of (template, radius,
        density, groupbit).  ``exact_number``: the counts per template add up to ``ntotal`` (the
        remainders are shared out by draws); otherwise each count is rounded by a draw."""
        n = len(self.templates)
        counts = [0] * n
        if not exact_number:
            for i in range(n):
                counts[i] = int(float(ntotal) * self.distweight[i] + self.random.uniform())
        else:
            remainder = [0.0] * n
            truncated = 0
            for i in range(n):
                counts[i] = int(float(ntotal) * self.distweight[i])
                truncated += counts[i]
                remainder[i] = float(ntotal) * self.distweight[i] - float(counts[i])
            gap = ntotal - truncated
            for _ in range(gap):
                r = self.random.uniform() * float(gap)
                j = 0
                rsum = remainder[0]
                while rsum < r and j < n - 1:
                    j += 1
                    rsum += remainder[j]
                counts[j] += 1
        # each template draws its particles in deck order; the list is wired largest first
        drawn = [self.templates[i].randomize(counts[i]) for i in range(n)]
        bits = insert_groupbit | self.groupbit
        out = []
        for i in self.distorder:
            t = self.templates[i]
            out += [(t, radius, density, t.groupbit | bits) for radius, density in drawn[i]]
        return out



@style("fix", "particledistribution/discrete/numberbased")
class FixParticledistributionDiscreteNumberbased(FixParticledistributionDiscrete):
    """fix particledistribution/discrete/numberbased: the same, the weights being number fractions."""


@style("fix", "particledistribution/discrete/massbased")
class FixParticledistributionDiscreteMassbased(FixParticledistributionDiscrete):
    """fix particledistribution/discrete/massbased: the same, the weights being mass fractions."""
