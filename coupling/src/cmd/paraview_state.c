/* <prefix>_paraview.py: a ParaView Python state written beside a coupled run's snapshots. It
 * opens the particles (<prefix>.xdmf) as spheres of their radius coloured by speed and the
 * machine (<prefix>_geom.xdmf, the Xdmf3 T reader, which keeps the part names as block names)
 * coloured by part, with the two side covers left out so that the inside shows. ParaView loads
 * it with File > Load State (a Python state file), `paraview --state=FILE` or `pvpython FILE`.
 * The files are found beside the state file when ParaView says where it is, else at the
 * absolute directory written into it. The part colours are categories annotated with the part
 * names (PART_NAMES), so the legend names the parts whatever reader opened the machine.
 * Python state files rather than .pvsm: a .pvsm lists every property of every proxy of one
 * ParaView version, this uses paraview.simple only; `pvpython FILE --pvsm` saves the loaded
 * state as <prefix>.pvsm for the ParaView at hand. */
#include "cmd.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dem/part.h>

static const char *const body =
    "import os\n"
    "from paraview import simple as pv\n"
    "\n"
    "here = os.path.dirname(os.path.abspath(__file__)) if '__file__' in globals() else ''\n"
    "if not os.path.exists(os.path.join(here, BASE + '.xdmf')):\n"
    "    here = DIR\n"
    "prefix = os.path.join(here, BASE)\n"
    "particles = pv.Xdmf3ReaderS(registrationName='particles', FileName=[prefix + '.xdmf'])\n"
    "machine = pv.Xdmf3ReaderT(registrationName='machine', FileName=[prefix + '_geom.xdmf'])\n"
    "view = pv.GetActiveViewOrCreate('RenderView')\n"
    "speed = pv.Calculator(registrationName='speed', Input=particles)\n"
    "speed.ResultArrayName = 'speed_m_s'\n"
    "speed.Function = 'mag(velocity_m_s)'\n"
    "spheres = pv.Glyph(registrationName='spheres', Input=speed, GlyphType='Sphere')\n"
    "spheres.ScaleArray = ['POINTS', 'radius_m']\n"
    "spheres.ScaleFactor = 2.0  # the glyph sphere has diameter 1\n"
    "spheres.GlyphMode = 'All Points'\n"
    "sd = pv.Show(spheres, view)\n"
    "pv.ColorBy(sd, ('POINTS', 'speed_m_s'))\n"
    "pv.GetColorTransferFunction('speed_m_s').RescaleTransferFunction(0.0, 2.0)\n"
    "inside = pv.ProgrammableFilter(registrationName='machine without covers', Input=machine)\n"
    "inside.OutputDataSetType = 'Same as Input'\n"
    "inside.Script = '''\n"
    "inp = self.GetInputDataObject(0, 0)\n"
    "out = self.GetOutputDataObject(0)\n"
    "leaves = []\n"
    "def walk(o):\n"
    "    for i in range(o.GetNumberOfBlocks()):\n"
    "        md = o.GetMetaData(i) if o.HasMetaData(i) else None\n"
    "        name = (md.Get(o.NAME()) if md else '') or ''\n"
    "        b = o.GetBlock(i)\n"
    "        if b is None or name.startswith('cover'):\n"
    "            continue\n"
    "        if b.IsA('vtkMultiBlockDataSet'):\n"
    "            walk(b)\n"
    "        else:\n"
    "            leaves.append((name, b))\n"
    "walk(inp)\n"
    "for k, (name, b) in enumerate(leaves):\n"
    "    out.SetBlock(k, b)\n"
    "    out.GetMetaData(k).Set(out.NAME(), name)\n"
    "'''\n"
    "md = pv.Show(inside, view)\n"
    "pv.ColorBy(md, ('CELLS', 'part'))\n"
    "lut = pv.GetColorTransferFunction('part')\n"
    "lut.ApplyPreset('Rainbow Uniform', True)\n"
    "lut.InterpretValuesAsCategories = 1\n"
    "lut.Annotations = [x for i, n in enumerate(PART_NAMES) if not n.startswith('cover')\n"
    "                   for x in (str(i), n)]\n"
    "md.SetScalarBarVisibility(view, True)\n"
    "view.CameraPosition = [0, -6, 0.8]\n"
    "view.CameraFocalPoint = [0, 0, 0.8]\n"
    "view.CameraViewUp = [0, 0, 1]\n"
    "view.ResetCamera()\n"
    "pv.GetAnimationScene().UpdateAnimationUsingDataTimeSteps()\n"
    "pv.Render(view)\n"
    "import sys\n"
    "if '--pvsm' in getattr(sys, 'argv', []):  # ParaView's XML state for this ParaView\n"
    "    pv.SaveState(prefix + '.pvsm')\n";

/* A Python string literal of s (quotes and backslashes escaped). */
static void py_str(FILE *o, const char *s)
{
    fputc('\'', o);
    for (; *s; s++) {
        if (*s == '\'' || *s == '\\') fputc('\\', o);
        fputc(*s, o);
    }
    fputc('\'', o);
}

int cmd_write_paraview_state(const char *cmd, dem_ctx *d, const char *prefix)
{
    char path[4200], dir[PATH_MAX], pdir[PATH_MAX], *text = NULL;
    size_t len = 0;
    const char *sl = strrchr(prefix, '/'), *base = sl ? sl + 1 : prefix;
    /* the directory of the prefix, absolute ("/" for a prefix "/run") */
    snprintf(pdir, sizeof pdir, "%.*s", sl ? (int)(sl - prefix) : 1, sl ? prefix : ".");
    if (!realpath(*pdir ? pdir : "/", dir)) memcpy(dir, pdir, sizeof dir);
    FILE *o = open_memstream(&text, &len);
    if (!o) {
        fprintf(stderr, "%s: %s_paraview.py: out of memory\n", cmd, prefix);
        return 1;
    }
    fprintf(o, "# ParaView state of the elevsim run '%s': File > Load State (Python state file),\n"
               "# `paraview --state=%s_paraview.py` or `pvpython %s_paraview.py`. Particles as\n"
               "# spheres coloured by speed, the machine coloured by part, side covers left out.\n",
            base, base, base);
    fputs("BASE = ", o);
    py_str(o, base);
    fputs("\nDIR = ", o);
    py_str(o, dir);
    fputs("\nPART_NAMES = [", o); /* by part index: the cell attribute `part` */
    for (int k = 0; k < dem_part_count(d); k++) {
        const char *nm = "";
        char un[32];
        if (dem_part_get_name(d, k, &nm) || !nm || !*nm) snprintf(un, sizeof un, "part %d", k), nm = un;
        if (k) fputs(", ", o);
        py_str(o, nm);
    }
    fputs("]\n", o);
    fputs(body, o);
    snprintf(path, sizeof path, "%s_paraview.py", prefix);
    if (fclose(o)) {
        fprintf(stderr, "%s: %s: out of memory\n", cmd, path);
        free(text);
        return 1;
    }
    const int rc = cmd_write_atomic(cmd, d, path, text, len, 0) ? 1 : 0;
    free(text);
    return rc;
}
