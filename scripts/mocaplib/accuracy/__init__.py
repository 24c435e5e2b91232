"""scripts/accuracy in parts: the job model (jobs), running them with the cache (runs), the
Markdown tables (tables) and the report (report)."""
