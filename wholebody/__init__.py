"""wholebody: does a LIPM balance controller's guarantee survive a full body?

The data path, one stage per subpackage (each imports only the stages before it):

    params -> lipm -> synthesis -> gait -> control -> body -> sim -> scenario -> record -> campaign
"""

__version__ = "0.1.0"
