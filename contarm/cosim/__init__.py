"""Co-simulation: ``fmu`` (the one FMU wrapper), ``scene`` and ``signals`` (scene files),
``master`` (``run_scene``, which picks a master), the two masters ``fixed_step`` (the
fixed-step co-simulation master) and ``monolithic`` (one CVODE over Model Exchange FMUs),
what both build on (``units``, ``python_pid``, ``plan``, ``result``), ``openloop`` (the arm FMU
alone on a grid), ``ssp`` (SSP packages, fmpy's SSP simulator), ``libcosim`` (a second master).
"""
