from saltation.analysis.reports.statistics.write import main

raise SystemExit(main())
