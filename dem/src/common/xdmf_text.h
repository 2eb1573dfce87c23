/* common/xdmf_text.h: the frame of the XDMF 2 sidecars every library writes ("XDMF Model and
 * Format", xdmf.org; read by ParaView's XDMF and Xdmf3 readers): the document with one
 * collection grid, its time stamps, and its end. Header-only and private to the libraries'
 * sources, as common/atomic_file.h; the grids inside are each writer's own. */
#ifndef ELEVSIM_COMMON_XDMF_TEXT_H
#define ELEVSIM_COMMON_XDMF_TEXT_H

#include <stdio.h>

/* The document's head and the opening of the collection grid `name` of type collection
 * ("Temporal": one child grid per time; "Spatial": parts at one time). */
static inline void xdmf_text_begin(FILE *o, const char *name, const char *collection)
{
    fprintf(o, "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
               "<Xdmf Version=\"2.0\">\n  <Domain>\n"
               "    <Grid Name=\"%s\" GridType=\"Collection\" CollectionType=\"%s\">\n",
            name, collection);
}

/* A grid's time stamp, indented by indent spaces; %.17g: the times read back exactly. */
static inline void xdmf_text_time(FILE *o, int indent, double t_s)
{
    fprintf(o, "%*s<Time Value=\"%.17g\"/>\n", indent, "", t_s);
}

/* s XML-escaped into o: safe inside an attribute value and in text (names, file names). */
static inline void xdmf_text_escaped(FILE *o, const char *s)
{
    for (; *s; s++) switch (*s) {
        case '&': fputs("&amp;", o); break;
        case '<': fputs("&lt;", o); break;
        case '>': fputs("&gt;", o); break;
        case '"': fputs("&quot;", o); break;
        default: fputc(*s, o);
        }
}

/* The end of the collection and of the document. */
static inline void xdmf_text_end(FILE *o) { fprintf(o, "    </Grid>\n  </Domain>\n</Xdmf>\n"); }

#endif
