"""A nominal yaw model from data (issue 17, item 3): manoeuvre data and the Nomoto fit.

:mod:`~srwnn.numeric.identify.data` gives the data (a simulated rudder zigzag on a plant, or
a user's logged CSV); :mod:`~srwnn.numeric.identify.fit` fits Nomoto's K, T, Norrbin's
cubic term and a bias by least squares (SciPy) and states the model's own figures beside
them. ``srwnn identify`` writes the fit as a design file's ``[nominal]`` table
(:mod:`srwnn.symbolic.plants.nominal`).
"""
