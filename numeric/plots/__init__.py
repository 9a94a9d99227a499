"""Figures (matplotlib Agg): Section IV's figures and the robust-modification figure."""
