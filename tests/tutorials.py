"""The LIGGGHTS tutorials (Debian's liggghts-doc, ``examples/LIGGGHTS/Tutorials_public``) that
pyliggghts runs unmodified, and how far the tests run them.

Each one's folder under ``tests/data/tutorials/<name>/`` is a copy of the tutorial's deck and the
files it reads, with two LIGGGHTS logs of the deck cut at ``until`` (crosscheck's ``--until``):
``log_liggghts.txt`` as the deck is, and ``log_liggghts_skin.txt`` with the neighbour skin 1.5
times as large — the same physics summed in another order, whose difference from the first is
LIGGGHTS' own spread (``tests/make_reference_tutorials.py`` writes them).
"""

from dataclasses import dataclass
from pathlib import Path

DATA = Path(__file__).parent / "data" / "tutorials"
SOURCE = Path("/usr/share/doc/liggghts/examples/LIGGGHTS/Tutorials_public")


@dataclass(frozen=True)
class Tutorial:
    name: str
    folder: str  # under Tutorials_public
    deck: str
    until: int
    files: tuple = ()  # the folders the deck reads

    @property
    def data(self):
        return DATA / self.name


TUTORIALS = (
    Tutorial("packing", "packing", "in.packing", 10001),
    Tutorial("insert_stream", "insert_stream", "in.insert_stream", 32001, ("meshes",)),
    Tutorial("meshGran", "meshGran", "in.meshGran", 10000, ("meshes",)),
    Tutorial("movingMeshGran", "movingMeshGran", "in.movingMeshGran", 6000, ("meshes",)),
    Tutorial("noCohesion", "cohesion", "in.noCohesion", 10001),
    Tutorial("newModels", "contactModels", "in.newModels", 5000),
    Tutorial("noHysteresis", "hysteresis", "in.noHysteresis", 10001),
    Tutorial("mesh_tet", "mesh_tet", "in.mesh_tet", 1001, ("data",)),
)

BY_NAME = {t.name: t for t in TUTORIALS}
