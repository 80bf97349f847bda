"""The robocheck command line: parsing options, calling analyses and reports; no science."""
