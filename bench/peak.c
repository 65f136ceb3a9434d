/* peak: runs a command and prints its wall time and peak memory.
 *
 *   bench_peak COMMAND [ARG]...
 *
 * Prints one line, "SECONDS MAXRSS_KB", on standard output and exits with
 * the command's status (128 + the signal when it was killed by one). The
 * command's own standard output goes to standard error, so that standard
 * output carries the figures alone. The peak is ru_maxrss of
 * getrusage(RUSAGE_CHILDREN) once the command has been waited for: the
 * largest resident high-water mark of the children, in kilobytes (Linux),
 * and the command is the only child. make bench uses this instead of
 * /usr/bin/time, which a fresh Debian does not have. */
#include <sys/resource.h>
#include <sys/wait.h>
#include <stdio.h>
#include <time.h>
#include <unistd.h>

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + ts.tv_nsec * 1e-9;
}

int main(int argc, char **argv)
{
    struct rusage ru;
    double t0;
    pid_t pid;
    int status;
    if (argc < 2) {
        fprintf(stderr, "usage: bench_peak COMMAND [ARG]...\n");
        return 2;
    }
    t0 = now();
    pid = fork();
    if (pid < 0) {
        perror("bench_peak: fork");
        return 2;
    }
    if (pid == 0) {
        if (dup2(STDERR_FILENO, STDOUT_FILENO) < 0) _exit(127);
        execvp(argv[1], argv + 1);
        perror(argv[1]);
        _exit(127);
    }
    if (waitpid(pid, &status, 0) < 0 || getrusage(RUSAGE_CHILDREN, &ru) < 0) {
        perror("bench_peak");
        return 2;
    }
    printf("%.3f %ld\n", now() - t0, ru.ru_maxrss);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}
