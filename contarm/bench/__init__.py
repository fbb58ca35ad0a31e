"""Benchmarks: ``core`` (ns per qddot evaluation), ``chain`` (the same for N sections),
``fmu`` (real-time factor, memory) and ``sweep`` (throughput of a sweep on 1, 2 and all workers).
"""
