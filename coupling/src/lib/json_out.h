/* json_out.h: the pieces of JSON the library's writers share (run summary, discharge sweep,
 * design report), private to coupling/src/lib. */
#ifndef ELEVSIM_CPL_JSON_OUT_H
#define ELEVSIM_CPL_JSON_OUT_H

#include <stdio.h>

/* s as the inside of a JSON string: quote, backslash and control characters escaped. */
static inline void cpl_json_escaped(FILE *f, const char *s)
{
    for (; s && *s; s++) {
        const unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\') fprintf(f, "\\%c", c);
        else if (c < 0x20) fprintf(f, "\\u%04x", c);
        else fputc(c, f);
    }
}

#endif
