"""Results: ``metrics`` (step metrics, the summary against the paper), ``plots`` (figures),
``results`` (the measured tables in docs/results/).
"""
