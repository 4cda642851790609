"""vs_drake"""
