"""Co-simulation: ``fmu`` (the one FMU wrapper), ``scene`` and ``signals`` (scene files),
``master`` (the fixed-step master), ``openloop`` (the arm FMU alone on a grid), ``ssp``
(SSP packages, fmpy's SSP simulator), ``libcosim`` (a second master).
"""
