build-iso/src/job/sched.o: src/job/sched.c src/job/sched.h \
 src/job/../core/err.h src/job/job.h src/job/../core/progress.h \
 src/job/job_impl.h
src/job/sched.h:
src/job/../core/err.h:
src/job/job.h:
src/job/../core/progress.h:
src/job/job_impl.h:
