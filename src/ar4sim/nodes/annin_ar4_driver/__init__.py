"""`annin_ar4_driver`'s nodes: the simulated twin that follows the real arm."""
