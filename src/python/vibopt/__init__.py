# python/vibopt/__init__.py: the vibopt Python module: load problems, analyse, optimise,
# change any quantity by name (Problem.mounts["front-left"].stiffness = ...), write the
# problem file back. The computing is the C extension _vibopt over libvibopt.
"""vibopt: engine-mount layout design from Python, over libvibopt.

    import vibopt
    p = vibopt.load("problems/engine.problem")
    r = p.analyze()
    print(r.modes.frequency_hz, r.modes.decoupling)
    p.mounts["front-left"].stiffness = [2e5, 2e5, 4e5]      # N/m, local u v w
    run = p.optimize(jobs=2)
    run.problem.write("engine-optimum.problem")

Every number is SI (m, rad, kg, N, N/m, N s/m, Hz); arrays are numpy. Errors of the
library raise vibopt.Error, with .file, .line, .column and .key when the message
has the FILE:LINE:COLUMN: key: form. The GIL is released while the library
computes, so analyses in several threads run side by side. See vibopt-python(3).
"""
import collections.abc

from ._vibopt import Error, Results, Run, library_version
from ._vibopt import Problem as _CProblem

__all__ = ["load", "loads", "Problem", "Results", "Run", "Error", "NoSuchAttribute", "Item",
           "Items", "Variables", "library_version"]
__version__ = library_version()

# the attributes an item of each list is known to have (for dir() and tab completion; the
# library decides what a key accepts)
_KNOWN = {
    "mounts": ("position", "orientation", "stiffness", "damping", "loss_factor", "travel",
               "rotational_stiffness", "rotational_damping"),
    "bodies": ("mass", "cog", "inertia"),
    "loads": ("force", "moment", "crank_torque"),
}
_SINGULAR = {"mounts": "mount", "bodies": "body", "loads": "load case"}
_LIST_KEY = {"mounts": "mounts", "bodies": "bodies", "loads": "loads"}


class NoSuchAttribute(Error, AttributeError):
    """An item attribute that is no numeric key: both a vibopt.Error and an AttributeError
    (so that hasattr() and getattr(item, name, default) work)."""


class Item:
    """One named item of a problem list (a mount, a body, a load case).

    Reading an attribute reads the quantity of that name by key path
    ("mounts[front-left].stiffness"), SI, as a float or a numpy array: a mount's
    position (3, m), orientation (3, rad), stiffness (3, N/m along local u v w),
    damping (3, N s/m), loss_factor, travel (6, m: the negative-side limits u v w, then
    the positive; NaN where none), rotational_stiffness (3, N m/rad),
    rotational_damping (3, N m s/rad); a body's mass (kg), cog (3, m), inertia (9, kg
    m^2: the tensor about the COG, row-major); a load case's force (3, N), moment (3,
    N m), crank_torque (N m). Assigning sets it from numbers (a list or array of any
    shape, read in C order; None, bools and strings raise TypeError), checked as the
    file is; only this item changes; vibopt.Error when refused, the problem unchanged.
    A name that is no numeric key raises vibopt.NoSuchAttribute (an AttributeError).
    item.text(key) / item.set_text(key, yaml) reach what is not a plain list of
    numbers (body, curves, dynamic:, attachment:, ...).
    """

    __slots__ = ("_problem", "_kind", "_name")

    def __init__(self, problem, kind, name):
        object.__setattr__(self, "_problem", problem)
        object.__setattr__(self, "_kind", kind)
        object.__setattr__(self, "_name", name)

    @property
    def name(self):
        """The item's name."""
        return self._name

    def key(self, attr):
        """The key path of attribute attr of this item."""
        return "%s[%s].%s" % (_LIST_KEY[self._kind], self._name, attr)

    def __getattr__(self, attr):
        if attr.startswith("_"):
            raise AttributeError(attr)
        try:
            return self._problem.get(self.key(attr))
        except Error as e:
            self._no_such(attr, e, "text")
            raise

    def __setattr__(self, attr, value):
        if attr.startswith("_") or attr == "name":
            raise AttributeError("%s cannot be set" % attr)
        try:
            self._problem.set(self.key(attr), value)
        except Error as e:
            self._no_such(attr, e, "set_text")
            raise

    def _no_such(self, attr, e, call):
        """Raise NoSuchAttribute when e says attr is no numeric key."""
        if "not a numeric key" not in str(e):
            return
        known = ", ".join(_KNOWN.get(self._kind, ()))
        raise NoSuchAttribute(
            "%s: not a numeric key of a %s (%s); item.%s(%r%s) reaches any key" % (
                self.key(attr), _SINGULAR[self._kind], known, call, attr,
                ", yaml" if call == "set_text" else "")) from None

    def text(self, attr=None):
        """The YAML text of the item (or of one of its keys) as it now stands."""
        key = "%s[%s]" % (_LIST_KEY[self._kind], self._name)
        return self._problem.get_text(key + ("." + attr if attr else ""))

    def set_text(self, attr, yaml):
        """Set one of the item's keys to YAML text (units allowed; a number without its
        unit is in the file's units: section, as in the file, not SI)."""
        self._problem.set_text(self.key(attr), yaml)

    def __dir__(self):
        return sorted(set(_KNOWN.get(self._kind, ())) | {"name", "key", "text", "set_text"})

    def __eq__(self, other):
        """The same item: the same name in the same list of the same Problem object."""
        if not isinstance(other, Item):
            return NotImplemented
        return (self._problem is other._problem and self._kind == other._kind and
                self._name == other._name)

    def __hash__(self):
        return hash((id(self._problem), self._kind, self._name))

    def __repr__(self):
        return "<vibopt %s %r>" % (_SINGULAR[self._kind], self._name)


class _Names:
    """What Items and Variables share: the names of one list of the problem (self._kind), in
    file order, with len(), iteration and `in`."""

    def names(self):
        """The names in file order."""
        return self._problem.names(self._kind)

    def __len__(self):
        return len(self.names())

    def __iter__(self):
        return iter(self.names())

    def __contains__(self, name):
        return name in self.names()


class Items(_Names, collections.abc.Mapping):
    """The named items of one list of a problem (mounts, bodies or load cases), in file
    order, as a read-only mapping name -> Item: items["name"] (KeyError when there is
    none), len(), iteration (names), `in`, .get(), .keys(), .values(), .items(); add(yaml)
    and del items["name"] change the list."""

    def __init__(self, problem, kind):
        self._problem = problem
        self._kind = kind

    def __getitem__(self, name):
        if name not in self.names():
            raise KeyError(name)
        return Item(self._problem, self._kind, name)

    def __delitem__(self, name):
        if name not in self.names():
            raise KeyError(name)
        self._problem.remove(self._kind, name)

    def add(self, yaml):
        """Add an item given as a YAML mapping (as the file would write it)."""
        self._problem.add(self._kind, yaml)

    def __repr__(self):
        return "<vibopt %s: %s>" % (self._kind, ", ".join(self.names()))


class Variables(_Names):
    """The design variables of a problem by name (the design: section's links), in file
    order: variables["front-x"] is the value (SI, or a stiffness factor); assigning it moves
    every target of the variable, mirror partners too (Problem.variable_set)."""

    def __init__(self, problem):
        self._problem = problem
        self._kind = "variables"

    def __getitem__(self, name):
        if name not in self.names():
            raise KeyError(name)
        return self._problem.variable_get(name)

    def __setitem__(self, name, value):
        if name not in self.names():
            raise KeyError(name)
        self._problem.variable_set(name, value)

    def __repr__(self):
        return "<vibopt variables: %s>" % ", ".join(
            "%s=%g" % (n, self[n]) for n in self.names())


class Problem(_CProblem):
    __doc__ = _CProblem.__doc__ + """

p.mounts["front-left"].stiffness, p.bodies["engine"].mass, p.loads["weight"]: the
items by name (vibopt.Items of vibopt.Item); p.variables["front-x"]: the design
variables; p.get(key) / p.set(key, value) by key path; p.analyze() -> Results;
p.optimize(jobs=N) -> Run; p.monte_carlo(), p.sensitivity(), p.doe();
p.write(path), p.text().
"""
    __slots__ = ()

    @property
    def mounts(self):
        """The mounts by name: p.mounts["front-left"].stiffness (N/m, local u v w)."""
        return Items(self, "mounts")

    @property
    def bodies(self):
        """The bodies by name: p.bodies["engine"].mass (kg), .cog (m), .inertia."""
        return Items(self, "bodies")

    def optimize(self, jobs=1, sensitivity=False, **optimizer):
        """optimize(jobs=1, sensitivity=False, **optimizer) -> Run

        Optimise the design section as the vibopt command does (the same numbers,
        whatever jobs), analyse both designs and everything the file asks for.
        Keywords of design.optimizer (algorithm="LN_SBPLX", max_evaluations=2000,
        starts=4, seed=3, ...) override the file's for this run, on a copy (this
        problem is not changed). Run.problem is the optimum as a Problem (write it
        with .write(path)), Run.results its Results, Run.json all of results.json.
        """
        p = self
        if optimizer:
            p = self.copy()
            for key, value in optimizer.items():
                p.set_text("design.optimizer." + key,
                           value if isinstance(value, str) else repr(value))
        return _CProblem.optimize(p, jobs=jobs, sensitivity=sensitivity)

    def write(self, path):
        """write(path)

        Write the problem file (atomically: a temporary file, then renamed), after reading
        its text back: a text the reader would refuse is not written (vibopt.Error, its
        line that of p.text()). The usual ones, each with a note on the error: a mount
        moved alone (mounts[...].position = ...) away from the mirror partner a design
        variable links it to (p.variables[name] = value moves them together); a study
        variant whose override no longer fits the changed design, an optimum's too
        (p.set_text("study", "~") drops the study: section).
        """
        try:
            _CProblem.write(self, path)
        except Error as e:
            _note_refused(self, e)
            raise

    def __copy__(self):
        return self.copy()

    def __deepcopy__(self, memo):
        return self.copy()

    @property
    def variables(self):
        """The design variables by name: p.variables["front-x"] = 0.25 moves both front mounts."""
        return Variables(self)

    @property
    def loads(self):
        """The static load cases by name: p.loads["weight"]."""
        return Items(self, "loads")


def _note_refused(problem, e):
    """A note for a write refused for the usual reasons: linked mounts that disagree (which
    design variable, and how to move its mounts together), a study variant that no longer
    fits the design (how to drop the study)."""
    import re
    if not hasattr(e, "add_note"):
        return
    m = re.match(r"design\.variables\[(\d+)\]", e.key or "")
    names = problem.names("variables")
    if m and "linked mounts disagree" in str(e) and int(m.group(1)) < len(names):
        name = names[int(m.group(1))]
        e.add_note("nothing was written (the line is that of p.text()); the design variable "
                   "%r links these mounts: set p.variables[%r] to move them together, or "
                   "set each of them" % (name, name))
    elif (e.key or "").startswith("study.variants[") and "makes variant" in str(e):
        e.add_note("nothing was written (the line is that of p.text()); the study: section's "
                   "override was written for the design as first read: "
                   "p.set_text('study', '~') drops the study, or change the variant "
                   "(p.set_text('study.variants[NAME].set', ...))")


def load(path):
    """load(path) -> Problem: read and validate a .problem file (vibopt.Error when bad)."""
    return Problem(path)


def loads(text, filename="<string>"):
    """loads(text, filename="<string>") -> Problem: read a problem from a string; filename
    is used in messages and to find relative tables. A text without name: takes the
    problem's name from filename: give name: or a filename like "mine.problem" (the
    default "<string>" is no safe name and is refused)."""
    return Problem(text=text, filename=filename)
