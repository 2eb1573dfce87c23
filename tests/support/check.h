/* tests/support/check.h: assertions that print got, want, error and tolerance (docs/style.md §8).
 * Header-only so every test is one .c file. A test returns check_summary() from main: it fails
 * when a check failed or when no check ran. */
#ifndef ELEVSIM_TESTS_CHECK_H
#define ELEVSIM_TESTS_CHECK_H

#include <math.h>
#include <stdio.h>
#include <string.h>

static int check_failures_ = 0, check_count_ = 0;

/* Relative error |got-want|/|want| <= tol. */
#define EXPECT_REL(got, want, tol, what) check_rel_((got), (want), (tol), (what), __FILE__, __LINE__)
/* Absolute error |got-want| <= tol. */
#define EXPECT_ABS(got, want, tol, what) check_abs_((got), (want), (tol), (what), __FILE__, __LINE__)
/* A condition, with a message. */
#define EXPECT_TRUE(cond, what) check_true_((cond), (what), #cond, __FILE__, __LINE__)
/* A status code equal to the expected one. */
#define EXPECT_CODE(got, want, what) check_code_((got), (want), (what), __FILE__, __LINE__)
/* A string containing a substring (for error messages naming file, line, key). */
#define EXPECT_HAS(str, sub, what) check_has_((str), (sub), (what), __FILE__, __LINE__)

static inline void check_rel_(double got, double want, double tol, const char *what,
                              const char *file, int line)
{
    double err = fabs(got - want) / (want != 0 ? fabs(want) : 1.0);
    int ok = err <= tol && isfinite(got);
    check_count_++;
    printf("%s %s: got %.9g want %.9g rel.err %.3g tol %.3g\n", ok ? "ok  " : "FAIL", what, got,
           want, err, tol);
    if (!ok) {
        check_failures_++;
        printf("     at %s:%d\n", file, line);
    }
}

static inline void check_abs_(double got, double want, double tol, const char *what,
                              const char *file, int line)
{
    double err = fabs(got - want);
    int ok = err <= tol && isfinite(got);
    check_count_++;
    printf("%s %s: got %.9g want %.9g abs.err %.3g tol %.3g\n", ok ? "ok  " : "FAIL", what, got,
           want, err, tol);
    if (!ok) {
        check_failures_++;
        printf("     at %s:%d\n", file, line);
    }
}

static inline void check_true_(int cond, const char *what, const char *expr, const char *file,
                               int line)
{
    check_count_++;
    printf("%s %s\n", cond ? "ok  " : "FAIL", what);
    if (!cond) {
        check_failures_++;
        printf("     (%s) at %s:%d\n", expr, file, line);
    }
}

static inline void check_code_(int got, int want, const char *what, const char *file, int line)
{
    check_count_++;
    printf("%s %s: status %d want %d\n", got == want ? "ok  " : "FAIL", what, got, want);
    if (got != want) {
        check_failures_++;
        printf("     at %s:%d\n", file, line);
    }
}

static inline void check_has_(const char *str, const char *sub, const char *what,
                              const char *file, int line)
{
    int ok = str && sub && strstr(str, sub) != NULL;
    check_count_++;
    printf("%s %s: \"%s\" contains \"%s\"\n", ok ? "ok  " : "FAIL", what, str ? str : "(null)",
           sub);
    if (!ok) {
        check_failures_++;
        printf("     at %s:%d\n", file, line);
    }
}

/* The test's exit status: 1 if a check failed or none ran (a test that checks nothing has
 * not shown its claim; a test that skips returns its skip code without calling this). */
static inline int check_summary(void)
{
    printf("%d checks, %d failed\n", check_count_, check_failures_);
    if (check_count_ == 0) {
        printf("FAIL no check ran\n");
        return 1;
    }
    return check_failures_ ? 1 : 0;
}

#endif
