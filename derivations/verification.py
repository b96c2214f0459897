"""Placeholder replaced below."""
def json_extra(p):
    return {}
