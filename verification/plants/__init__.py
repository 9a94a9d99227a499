"""Checks of the plant library against physics and Prestero's figures, and its certificate."""
