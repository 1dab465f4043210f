"""The tools of a course, built on the library and below nothing of it: grading a class
(`grading`, which runs each submission's code in a process of its own, `answers`, confined by
`sandbox`; `gradescope` packs it as an autograder), what a submission is (`submission`), the
teacher's edition (`edition`) and the rendered book (`site`)."""
