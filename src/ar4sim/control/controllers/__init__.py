"""Controllers: the base contract and the controller types ar4sim ships."""
