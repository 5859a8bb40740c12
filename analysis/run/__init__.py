"""One run's analysis: the dump read with MDAnalysis (``dump``), grain and wind profiles
(``profiles``), the HDF5 result and a study's summary (``results``), a study's numbers and
fits over single runs (``aggregate``), its figures (``figures``), the movie (``movie``) and
the comparison of studies (``compare``)."""
