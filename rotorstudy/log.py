"""Logging set-up shared by the command line and the Snakemake scripts."""
import logging
import sys

FORMAT = "%(asctime)s %(levelname)s %(name)s: %(message)s"


def setup_logging(logfile=None, level=logging.INFO):
    """Send log records to the console (stderr) and, if given, to a log file.

    Uncaught exceptions are logged too, so a failed job's traceback ends up in its log file.

    Parameters
    ----------
    logfile : str or os.PathLike, optional
        File to write (overwritten), e.g. a Snakemake rule's ``log[0]``.
    level : int or str, optional
        Level of the root logger.
    """
    handlers = [logging.StreamHandler()]
    if logfile is not None:
        handlers.append(logging.FileHandler(logfile, mode="w", encoding="utf-8"))
    logging.basicConfig(level=level, format=FORMAT, handlers=handlers, force=True)
    logging.captureWarnings(True)

    def log_uncaught(exc_type, exc, tb):
        logging.getLogger("rotorstudy").critical("uncaught exception", exc_info=(exc_type, exc, tb))

    sys.excepthook = log_uncaught
