"""One generated report per study, each read from committed per-run records and written
atomically: ``statistics`` (docs/statistics/), ``sensitivity`` (docs/sensitivity.md),
``finite_size`` (docs/finite_size.md), ``flux_law`` (docs/flux_law.md), ``flux_windows``
(docs/finite_size_flux.md), ``letter`` (docs/letter.md), ``claims`` (the opening table of
docs/results.md); ``field`` holds the field measurements they compare with (data/)."""
