# filled by the framework
