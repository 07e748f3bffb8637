"""pyliggghts: run LIGGGHTS input decks with a numba DEM engine."""

__version__ = "0.1.0"
