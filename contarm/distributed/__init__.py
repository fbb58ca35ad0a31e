"""Many runs at once, on Dask (``dask.distributed``): parameter sweeps and calibration.

- ``design``: the runs of a sweep (grid, random or Latin-hypercube samples, CSV rows);
- ``runner``: one run as one row, on FMU instances kept between runs (``Pool``);
- ``cluster``: where runs happen (a LocalCluster of worker processes, a remote scheduler, or
  this process), the worker plugins that ship and extract the FMUs once per worker, batches;
- ``sweep``: a sweep into one Parquet file, resumable; ``sweep_plots``: its figures;
- ``fit``: least-squares calibration of parameters to target metrics or a measured series.

This layer uses the library (``paths``, ``model``, ``control``, ``cosim``, ``analysis``);
``studies``, ``bench`` and the command line use it.
"""
