"""h9: structural dynamics of a free-flying helicopter with an elastic articulated rotor.

Data flow: configuration (:mod:`h9.config`) -> model (:mod:`h9.structure` FEM or :mod:`h9.mbs` Exudyn)
-> :class:`h9.linear.LinearSystem` -> analysis (:mod:`h9.analysis`) -> modes (:mod:`h9.modes`)
-> sweeps -> plots and tables.
"""

__version__ = "0.1.0"
