"""Analyses of a LinearSystem: frozen eigen-analysis, multiblade coordinates (MBC), Floquet."""
