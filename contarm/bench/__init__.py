"""Benchmarks: ``core`` (ns per qddot evaluation), ``chain`` (the same for N sections) and
``fmu`` (real-time factor, memory).
"""
