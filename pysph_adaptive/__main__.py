"""Command line: ``python -m pysph_adaptive list`` prints the scenes."""
import argparse
import sys


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog='pysph-adaptive', description='Adaptive-resolution two-phase '
        'SPH on PySPH (Yang & Kong).')
    sub = parser.add_subparsers(dest='command')
    sub.add_parser('list', help='list the scenes with their run times')
    args = parser.parse_args(argv)
    if args.command == 'list':
        from .catalogue import table
        print(table())
        return 0
    parser.print_help()
    return 0 if args.command is None else 2


if __name__ == '__main__':
    sys.exit(main())
