"""Built-in world files (see ``sim.world`` for the format); a package so they ship as data."""
