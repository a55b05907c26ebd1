// (configured, never compiled)
