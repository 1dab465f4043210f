"""What carries the book and the figures, apart from the paper's code: `runs` (an experiment's
call as plain data, cached under a key of the code it runs; `compute`), `executors` (serial,
a process pool or dask), `lifetime` (child processes that end with their parent) and
`notebook` (the chapters' one switch between reading mode and the tests' short runs,
DIMRIG_TEST)."""
