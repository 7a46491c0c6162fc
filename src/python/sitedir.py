# python/sitedir.py: where make install puts the vibopt package: the interpreter's platlib
# directory under the prefix given (Debian: /usr/local/lib/python3.X/dist-packages for
# /usr/local, the directory its python3 searches; elsewhere PREFIX/lib/python3.X/site-packages).
import sys
import sysconfig

prefix = sys.argv[1].rstrip("/") if len(sys.argv) > 1 else "/usr/local"
schemes = sysconfig.get_scheme_names()
if "posix_local" in schemes and prefix.endswith("/local"):
    base = prefix[: -len("/local")]
    print(sysconfig.get_path("platlib", "posix_local", vars={"base": base, "platbase": base}))
else:
    print(sysconfig.get_path("platlib", "posix_prefix", vars={"base": prefix, "platbase": prefix}))
