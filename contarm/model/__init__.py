"""The arm model in Python: ``params`` (the parameter record), ``twin`` (the numpy
reference implementation), ``core`` (ctypes binding of the C dynamics core).
"""
