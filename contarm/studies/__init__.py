"""The studies that use the library: ``scenes`` (the paper's scenes, run and run-all),
``steps``, ``reference``, ``extreme``, ``workprecision``, ``stability``, ``msf`` and
``report``, which gathers them; ``calibration``, the fluid coefficients fitted to the paper
(on ``contarm.distributed``).
"""
