"""contarm: simulation of a variable-length continuum arm section (Godage et al. 2011).

Modules: ``params`` (the parameter record), ``twin`` (numpy reference implementation of
MODEL.md), ``core`` (ctypes binding of the C dynamics core), and the FMU-side tooling.
"""
