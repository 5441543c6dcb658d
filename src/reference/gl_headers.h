/* gl_headers.h — Mesa's GL headers, included once with the warnings they
 * trip under -Wpedantic -Wstrict-prototypes silenced for them alone
 * (internal to src/reference/, OSMesa builds only).  Only osmesa.c, the one
 * file that knows the context API, defines SL_GL_WANT_OSMESA first. */
#ifndef SCANLIT_GL_HEADERS_H
#define SCANLIT_GL_HEADERS_H

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wstrict-prototypes"
#endif
#include <GL/gl.h>
#include <GL/glext.h>
#ifdef SL_GL_WANT_OSMESA
#include <GL/osmesa.h>
#endif
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

#endif
