"""dlfkit: dynamic load factors of girder bridges under trucks (Hwang & Nowak 1989)."""
__version__ = "0.1.0"
