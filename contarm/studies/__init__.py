"""The studies that use the library: ``scenes`` (the paper's scenes, run and run-all),
``steps``, ``reference``, ``extreme``, ``workprecision``, ``stability``, ``msf`` and
``report``, which gathers them.
"""
