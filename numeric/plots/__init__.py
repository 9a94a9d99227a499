"""Figures (matplotlib Agg): Section IV's figures, the robust-modification and certificate
figures; save.py is the one way a figure is written (PNG, atomic, never over a file)."""
