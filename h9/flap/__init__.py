"""Flap response by Peters and Ormiston's generalized harmonic balance (NASA TN D-7856)."""
