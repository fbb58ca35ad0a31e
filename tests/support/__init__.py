"""Helpers of the test suite (no tests here): imported as ``support.<module>`` by the test files,
which pytest runs with ``tests/`` on ``sys.path``.

- ``build``: the build directory and the products in it (one place, no hand-built paths);
- ``states``: random states of the arm and of the N-section chain, an elementwise RK4;
- ``fmu_helpers``: the arm FMUs through fmpy (``Arm``), addressed by variable names;
- ``pid_fmu``: the JointPID FMU through fmpy (``PIDFMU``);
- ``fmu_state``: an arm FMU's serialised state, field by field (to corrupt one);
- ``signal_fmu``: the Signal FMU through fmpy (``SignalFMU``).
"""
