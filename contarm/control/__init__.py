"""The controller: ``pid``, the sampled joint-space PID law of the JointPID FMU, in Python.
"""
