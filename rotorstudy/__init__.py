"""rotorstudy: variable-fidelity optimal control of helicopter manoeuvres (Bo-105, models M1–M4)."""

__version__ = "0.1.0"
