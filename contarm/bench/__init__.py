"""Benchmarks: ``core`` (ns per qddot evaluation) and ``fmu`` (real-time factor, memory).
"""
