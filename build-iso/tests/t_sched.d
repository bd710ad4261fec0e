build-iso/tests/t_sched.o: tests/t_sched.c src/job/job.h \
 src/job/../core/err.h src/job/../core/progress.h src/job/sched.h \
 src/job/job.h tests/t.h
src/job/job.h:
src/job/../core/err.h:
src/job/../core/progress.h:
src/job/sched.h:
src/job/job.h:
tests/t.h:
