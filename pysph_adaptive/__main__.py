"""Command line of the package.

* ``python -m pysph_adaptive list``: the scenes, with their quick run times;
* ``python -m pysph_adaptive run <scene> [options]``: run a scene (the same
  as ``python examples/<scene>.py [options]``; ``--help`` lists them);
* ``python -m pysph_adaptive options``: the option table (markdown, as in
  the README);
* ``python -m pysph_adaptive vtk <output dir>``: VTK files and a ParaView
  ``.pvd`` index with the simulation times.
"""
import argparse
import sys


def _refuse(exc):
    """One line naming what was wrong; exit status 2."""
    sys.stderr.write('error: %s\n' % exc)
    return 2


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog='pysph-adaptive', description='Adaptive-resolution two-phase '
        'SPH on PySPH (Yang & Kong).')
    sub = parser.add_subparsers(dest='command')
    sub.add_parser('list', help='list the scenes with their run times')
    run = sub.add_parser('run', help='run a scene', add_help=False)
    run.add_argument('scene')
    run.add_argument('args', nargs=argparse.REMAINDER)
    sub.add_parser('options', help='print the option table (markdown)')
    vtk = sub.add_parser('vtk', help='write VTK files and a ParaView .pvd '
                         'index of an output directory')
    vtk.add_argument('output_dir')
    args = parser.parse_args(argv)
    if args.command == 'list':
        from .catalogue import table
        print(table())
        return 0
    if args.command == 'run':
        from .scenes import scene_class
        try:
            cls = scene_class(args.scene)
        except ValueError as exc:
            return _refuse(exc)
        cls(fname=args.scene).run_scene(args.args)
        return 0
    if args.command == 'options':
        from .options import markdown_table
        sys.stdout.write(markdown_table())
        return 0
    if args.command == 'vtk':
        from .viewing import write_vtk
        try:
            pvds = write_vtk(args.output_dir)
        except ValueError as exc:
            return _refuse(exc)
        for pvd in pvds:
            print('pysph_adaptive: wrote', pvd)
        return 0
    parser.print_help()
    return 0 if args.command is None else 2


if __name__ == '__main__':
    sys.exit(main())
