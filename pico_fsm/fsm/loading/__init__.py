"""The loader's steps (:mod:`pico_fsm.fsm.loader` runs them in this order).

1. :mod:`.read` — read a YAML file (and, for an ``include``, the file it names), apply ``--set``
   overrides, and set up the file's names: its ``library:`` list and ``defaults:``.
2. :mod:`.parse` — the shape of states and transitions: keys, names, children, includes; each
   condition, action and controller is resolved against the file's libraries by :mod:`.calls`.
3. :mod:`.resolve` — state references (transitions' sources and destinations, state-valued
   parameters), once every state is known.
4. :mod:`.validate` — whole-machine checks on the built spec: controllers, reachability.

:mod:`.context` holds what the steps share: the errors found so far and the files read.
"""
