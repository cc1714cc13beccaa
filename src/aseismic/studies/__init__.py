"""Studies: one module per seed result, each a ``run(options) -> StudyResult``."""
