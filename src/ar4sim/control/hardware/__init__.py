"""Hardware components: their description (`info`), contract (`component`) and the mock system."""
