"""dump mesh/stl: surface meshes as STL files, one per snapshot (LIGGGHTS 3.8's dump_mesh_stl.cpp).

    dump ID group mesh/stl N file [binary] [region ID] [all|local|ghost] [mesh-IDs...]

The file name must hold ``*`` (replaced by the step).  Without mesh IDs the dump takes every
``fix mesh/surface*`` defined before it, in deck order.  Each snapshot is one ASCII solid:

    solid LIGGGHTS_STL_EXPORT
      facet normal %g %g %g
        outer loop
          vertex %g %g %g   (three times)
        endloop
      endfacet
    endsolid LIGGGHTS_STL_EXPORT

with the meshes' triangles one after the other, each with its current unit normal and corners:
a mesh that ``fix move/mesh`` moves is written where it is at the snapshot's step.  ``binary``
(any word starting with it, as LIGGGHTS reads it) writes the binary layout instead: an 80-byte
header, the triangle count (uint32), then per triangle the normal and corners as float32 and a
zero uint16.  ``region ID`` keeps the triangles whose centre is in the region.  One process holds
every triangle and there are no ghost triangles: ``local`` and ``all`` write all of them,
``ghost`` none.  The dump's group is not used (LIGGGHTS' neither).
"""

import numpy as np

from ..deck.signature import Arg, Signature, Word
from ..registry import style
from .dump_base import N_FILE, Dump, region_match

HEADER = "solid LIGGGHTS_STL_EXPORT\n"
FOOTER = "endsolid LIGGGHTS_STL_EXPORT\n"
FACET = ("  facet normal {:g} {:g} {:g}\n    outer loop\n      vertex {:g} {:g} {:g}\n"
         "      vertex {:g} {:g} {:g}\n      vertex {:g} {:g} {:g}\n    endloop\n  endfacet\n")
BINARY_TITLE = "STL File written by LIGGGHTS"
UNKNOWN = "Illegal dump mesh/stl command, unknown keyword or mesh"


def mesh_fixes(sim):
    """The ``fix mesh/surface*`` of the deck, in its order (Modify::find_fix_style's prefix match)."""
    return [f for f in sim.fixes if (f.style_name or "").startswith("mesh/surface")]


@style("dump", "mesh/stl")
class DumpMeshSTL(Dump):
    signature = Signature("dump mesh/stl", args=N_FILE, rest=Arg(
        "keyword|mesh-ID", Word(), attr="items",
        doc="binary, region ID, all, local, ghost, or a fix mesh/surface (default: all of them)"))

    def __init__(self, sim, cmd):
        super().__init__(sim, cmd)
        items = list(self.read_words().items)
        self.stl_binary = False
        self.region = None
        self.what = "local"
        self.mesh_ids = []
        k = 0
        while k < len(items):
            word = items[k]
            if word.startswith("binary"):
                self.stl_binary = True
            elif word == "region":
                if k + 1 >= len(items):
                    raise cmd.error("Illegal dump mesh/stl command, not enough arguments")
                region = sim.regions.get(items[k + 1])
                if region is None:
                    raise cmd.error("Illegal dump mesh/stl command, region ID does not exist")
                self.region = region
                k += 1
            elif word in ("all", "local", "ghost"):
                self.what = word
            elif sim.find_fix(word) is not None:
                if word not in sim.meshes:
                    raise cmd.error(f"Dump mesh/stl: fix {word} is not a fix mesh/surface")
                self.mesh_ids.append(word)
            elif word in sim.regions:
                raise cmd.error("Illegal dump mesh/stl command, region found, but not of style 'mesh/tet'")
            else:
                raise cmd.error(UNKNOWN)
            k += 1
        if not self.mesh_ids:
            self.mesh_ids = [f.id for f in mesh_fixes(sim)]
            if not self.mesh_ids:
                sim.warning("Dump mesh/stl cannot find any fix of type 'mesh/surface' to dump")

    def init_style(self):
        if not self.multifile:
            raise self.cmd.error("You should use a filename like 'dump*.stl' for the 'mesh/stl' command to "
                                 "produce one file per time-step")

    def facets(self):
        """(normals (n,3), corners (n,3,3)) of the snapshot's triangles, mesh after mesh."""
        normals, corners = [], []
        for mid in self.mesh_ids:
            mesh = self.sim.meshes.get(mid)
            if mesh is None or self.what == "ghost":
                continue
            nodes = np.asarray(mesh.nodes, dtype=np.float64)
            normal = np.asarray(mesh.normal, dtype=np.float64)
            if self.region is not None:
                keep = region_match(self.region, nodes.mean(axis=1))
                nodes, normal = nodes[keep], normal[keep]
            normals.append(normal)
            corners.append(nodes)
        if not normals:
            return np.zeros((0, 3)), np.zeros((0, 3, 3))
        return np.concatenate(normals), np.concatenate(corners)

    def write_snapshot(self, fp):
        normals, corners = self.facets()
        if self.stl_binary:
            rows = np.zeros(len(normals), dtype=[("values", "<f4", (12,)), ("attribute", "<u2")])
            rows["values"][:, :3] = normals
            rows["values"][:, 3:] = corners.reshape(-1, 9)
            fp.write(BINARY_TITLE.ljust(80).encode() + np.uint32(len(normals)).tobytes() + rows.tobytes())
            return
        values = np.concatenate([normals, corners.reshape(-1, 9)], axis=1)
        # a snapshot holds as many lines as the meshes have triangles: formatted every N steps
        text = "".join(FACET.format(*row) for row in values.tolist())
        fp.write((HEADER + text + FOOTER).encode())
