"""The loops joined: per-structure jobs, executors, the run."""
