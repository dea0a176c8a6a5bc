"""FEMBS side: Exudyn kinematic tree (rigid parts, hinges) with modally reduced FE blades (docs/fembs.md)."""
